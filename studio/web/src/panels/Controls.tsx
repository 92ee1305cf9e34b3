// The run's controls: live (play, pause, step one wave, step 0.1 s, speed, stop) and
// replay (play at x1 / x10 / x100, the timeline slider).
import type { ControlAction } from "../api";
import type { LiveRun, ReplayRun } from "../model";
import type { ViewMode } from "../world/WorldCanvas";

const fmtT = (t: number) => t.toFixed(2);

export function LiveControls({ run, onControl }: { run: LiveRun; onControl(a: ControlAction, v?: number): void }) {
  const f = run.latest();
  const state = f?.state ?? "connecting";
  const speed = f?.speed;
  const finished = state === "finished";
  return (
    <div className="controls" data-testid="live-controls">
      <button onClick={() => onControl("play")} disabled={finished || state === "running"} title="play">
        ▶ Play
      </button>
      <button onClick={() => onControl("pause")} disabled={state !== "running"} title="pause">
        ‖ Pause
      </button>
      <button onClick={() => onControl("step_wave")} disabled={finished} title="run one wave of one robot's diagram">
        Step wave
      </button>
      <button onClick={() => onControl("step")} disabled={finished} title="run 0.1 s of simulated time">
        Step 0.1 s
      </button>
      <span className="group" title="speed">
        {[
          [1, "×1"],
          [10, "×10"],
          [0, "max"],
        ].map(([v, label]) => (
          <button key={label} className={speed === v ? "on" : ""} onClick={() => onControl("speed", v as number)}>
            {label}
          </button>
        ))}
      </span>
      <button onClick={() => onControl("stop")} disabled={finished} title="finish the run: its summary is written">
        ■ Stop
      </button>
      <span className="clock" data-testid="clock">
        t = <b>{fmtT(f?.t ?? 0)}</b> / {fmtT(run.header?.duration ?? 0)} s
      </span>
      <span className="rtf" title="real-time factor: simulated seconds per wall second">
        ×{(f?.rtf ?? 0).toFixed(1)} real time
      </span>
      <span className={`state ${state}`} data-testid="state">
        {state}
      </span>
    </div>
  );
}

export function ReplayControls({ run, onChange }: { run: ReplayRun; onChange(): void }) {
  const speeds = [1, 10, 100];
  return (
    <div className="controls replay" data-testid="replay-controls">
      <button
        onClick={() => {
          if (run.playing) run.pause();
          else run.play();
          onChange();
        }}
      >
        {run.playing ? "‖ Pause" : "▶ Play"}
      </button>
      <span className="group">
        {speeds.map((s) => (
          <button
            key={s}
            className={run.speed === s ? "on" : ""}
            onClick={() => {
              run.speed = s;
              onChange();
            }}
          >
            ×{s}
          </button>
        ))}
      </span>
      <input
        type="range"
        className="timeline"
        data-testid="timeline"
        min={run.start}
        max={run.duration}
        step={0.01}
        value={run.t}
        onChange={(e) => {
          run.seek(parseFloat(e.target.value));
          onChange();
        }}
      />
      <span className="clock" data-testid="clock">
        t = <b>{fmtT(run.t)}</b> / {fmtT(run.duration)} s
      </span>
      <span className="state replay">replay</span>
    </div>
  );
}

export function ViewButtons({ mode, onMode, canFollow }: { mode: ViewMode; onMode(m: ViewMode): void; canFollow: boolean }) {
  return (
    <span className="group view-buttons">
      <button className={mode === "fit" ? "on" : ""} onClick={() => onMode("fit")} title="keep everything in view">
        Fit
      </button>
      <button className={mode === "follow" ? "on" : ""} disabled={!canFollow} onClick={() => onMode("follow")} title="keep the selected robot in the middle">
        Follow
      </button>
      <span className="hint">drag: pan · wheel: zoom · click a robot: select</span>
    </span>
  );
}
