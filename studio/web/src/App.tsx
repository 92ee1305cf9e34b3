// Formica Studio, one page: the project on the left, the world in the middle with the
// run's controls and its events, the selected robot on the right.
import { useCallback, useEffect, useMemo, useRef, useState } from "react";
import * as api from "./api";
import { dirname, fromView, joinPath, loadRobotDiagram, registerDiagram, type DiagramFile } from "./diagram/load";
import { Editor } from "./editor/Editor";
import { NewDiagram, TabBar } from "./editor/Tabs";
import { Readme } from "./panels/Readme";
import { LiveRun, ReplayRun, type WireSeries } from "./model";
import { LiveControls, ReplayControls, ViewButtons } from "./panels/Controls";
import { EventsLog } from "./panels/EventsLog";
import { OperatorPanel } from "./panels/OperatorPanel";
import { DiagnosticList, ProjectPanel } from "./panels/ProjectPanel";
import { BreakpointForm, DiagramPanel, PausedBanner, RobotList } from "./panels/RobotPanel";
import { TunePanel, type TunedBlock } from "./panels/TunePanel";
import { parseRun, type RunTexts } from "./replay";
import { hook } from "./testhook";
import type { BreakCondition, Breakpoint, Diagnostic, Project, ProjectFile } from "./types";
import { WorldCanvas, type ViewMode } from "./world/WorldCanvas";

type Source = LiveRun | ReplayRun;

function useTick(ms: number) {
  const [, set] = useState(0);
  useEffect(() => {
    const h = setInterval(() => set((n) => n + 1), ms);
    return () => clearInterval(h);
  }, [ms]);
}

/** A path as the project's files name it: relative to the project folder. */
function inProject(path: string, dir: string | undefined): string {
  if (dir && path.startsWith(dir + "/")) return path.slice(dir.length + 1);
  return path;
}

interface RunProblem {
  message: string;
  diagnostics: Diagnostic[];
}

function useProject(enabled: boolean) {
  const [project, setProject] = useState<Project | null>(null);
  const [error, setError] = useState<string | null>(null);
  const [runFolders, setRunFolders] = useState<api.RunFolder[]>([]);
  const refresh = useCallback(() => {
    if (!enabled) return;
    api
      .getProject()
      .then(async (p) => {
        setProject(p);
        setError(null);
        setRunFolders(await api.listRunFolders(p));
      })
      .catch((e) => setError(`Cannot read the project: ${e.message ?? e}`));
  }, [enabled]);
  useEffect(refresh, [refresh]);
  return { project, error, runFolders, refresh };
}

const emptySeries = new Map<string, WireSeries>();

interface DiagramState {
  path: string | null;
  error: string | null;
  /** Every wire's probe name (the server's view; none for a file). */
  probes: string[];
}

function probesOf(d: DiagramFile): string[] {
  const out = new Set<string>();
  const walk = (x: DiagramFile) => {
    for (const w of x.wires) if (w.probe) out.add(w.probe);
    Object.values(x.subs ?? {}).forEach(walk);
  };
  walk(d);
  return [...out].sort();
}

export function App({ inlined }: { inlined?: RunTexts }) {
  const { project, error, runFolders, refresh } = useProject(!inlined);
  const [source, setSource] = useState<Source | null>(null);
  const [scenarioPath, setScenarioPath] = useState<string>("");
  const [active, setActive] = useState<string | null>(null);
  const [problem, setProblem] = useState<RunProblem | null>(null);
  const [selected, setSelected] = useState<string | null>(null);
  const [mode, setMode] = useState<ViewMode>("fit");
  const [diagram, setDiagram] = useState<DiagramState>({ path: null, error: null, probes: [] });
  const [plotted, setPlotted] = useState<string[]>([]);
  const [selectedWire, setSelectedWire] = useState<string | null>(null);
  const [breakpoints, setBreakpoints] = useState<Breakpoint[]>([]);
  const closeStream = useRef<(() => void) | null>(null);
  const [, redraw] = useState(0);
  // The editor's tabs (diagram files); "" is the world.
  const [tabs, setTabs] = useState<string[]>([]);
  const [tab, setTab] = useState("");
  const [dirty, setDirty] = useState<Record<string, boolean>>({});
  const [creating, setCreating] = useState(false);
  const [tuned, setTuned] = useState<TunedBlock | null>(null);
  const openTab = useCallback((path: string) => {
    setTabs((t) => (t.includes(path) ? t : [...t, path]));
    setTab(path);
  }, []);
  const onDirty = useCallback((path: string, d: boolean) => setDirty((x) => (x[path] === d ? x : { ...x, [path]: d })), []);
  useTick(100);

  const stream = useCallback((run: LiveRun, robot: string | null) => {
    closeStream.current?.();
    run.robot = robot;
    run.lastWires = {};
    closeStream.current = api.openStream(run.id, robot, {
      header: (h) => run.onHeader(h),
      frame: (f) => {
        hook.received++;
        run.onFrame(f);
      },
      event: (e) => run.onEvent(e),
      paused: (p) => run.onPaused(p),
      finished: (f) => run.onFinished(f),
      error: (m) => (run.error = m),
    });
  }, []);
  useEffect(() => () => closeStream.current?.(), []);

  const reset = (next: Source | null, path: string) => {
    closeStream.current?.();
    closeStream.current = null;
    setSource(next);
    setActive(path);
    setSelected(null);
    setPlotted([]);
    setSelectedWire(null);
    setBreakpoints([]);
    setProblem(null);
    setDiagram({ path: null, error: null, probes: [] });
    setMode("fit");
  };

  // The project's diagrams, for the README tabs' pictures: once per listing, not per frame.
  const diagramPaths = useMemo(() => project?.files.filter((f) => f.kind === "diagram").map((f) => f.path) ?? [], [project]);

  // A README's link to a scenario: the world tab, and a run of it (paused, as from the list).
  const runFromReadme = (path: string) => {
    setTab("");
    const f = project?.files.find((x) => x.path === path);
    void startRun(f ?? { path, kind: "scenario", name: path, doc: "", errors: 0, warnings: 0, diagnostics: [] });
  };

  const startRun = async (f: ProjectFile) => {
    reset(null, f.path);
    setScenarioPath(f.path);
    try {
      const id = await api.createRun(f.path);
      const run = new LiveRun(id);
      setSource(run);
      stream(run, null);
    } catch (e) {
      const body = e instanceof api.ApiError ? e.body : null;
      setProblem({ message: String((e as Error).message ?? e), diagnostics: (body?.diagnostics as Diagnostic[]) ?? [] });
    }
  };

  const openReplay = async (texts: RunTexts | string) => {
    const name = typeof texts === "string" ? texts : texts.name;
    reset(null, name);
    try {
      const rec = parseRun(typeof texts === "string" ? await api.loadRunFolder(texts) : texts);
      setScenarioPath(inProject(rec.header.file || rec.header.scenario, project?.dir));
      setSource(new ReplayRun(rec));
    } catch (e) {
      setProblem({ message: `Cannot replay ${name}: ${(e as Error).message ?? e}`, diagnostics: [] });
    }
  };

  useEffect(() => {
    if (inlined) void openReplay(inlined);
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [inlined]);

  /** A robot's diagram file as a project path: the header names it absolute, or as the
   *  scenario does (relative to the scenario's folder). */
  const fileOfRobot = (diagram: string) => (diagram.startsWith("/") ? inProject(diagram, project?.dir) : joinPath(dirname(scenarioPath), diagram));
  const live = source instanceof LiveRun ? source : null;
  const replay = source instanceof ReplayRun ? source : null;
  /** The diagram files of the live run's robots, as project paths. */
  const runFiles = new Set(
    (live?.header?.robots ?? []).map((r) => fileOfRobot(r.diagram)),
  );

  const select = (name: string | null) => {
    setSelected(name);
    setTuned(null);
    setPlotted([]);
    setSelectedWire(null);
    if (source instanceof LiveRun) stream(source, name);
    const info = source?.header?.robots.find((r) => r.name === name);
    if (!info || !name) return setDiagram({ path: null, error: null, probes: [] });
    const file = () => loadRobotDiagram(scenarioPath, inProject(info.diagram, project?.dir));
    // A live run: the server's view of the robot's diagram (with the wires' probe names);
    // the file itself only when that fails (and for a replay).
    const view = live
      ? api.getRunDiagram(live.id, name).then((v) => {
          const d = fromView(v, `run:${live.id}:${name}`);
          registerDiagram(d);
          return d;
        })
      : Promise.reject(new Error("no live run"));
    view
      .catch(file)
      .then((d) => setDiagram({ path: d.path, error: null, probes: probesOf(d) }))
      .catch((e) => setDiagram({ path: null, error: `Cannot open ${info.diagram}: ${e.message ?? e}`, probes: [] }));
  };

  /** The selected robot's diagram file as a project path (the header names it as the
   *  scenario does, relative to the scenario's folder). */
  const robotFile = (name: string) => {
    const info = source?.header?.robots.find((r) => r.name === name);
    return info ? fileOfRobot(info.diagram) : null;
  };
  const frame = source?.latest() ?? null;
  const header = source?.header ?? null;

  // A run that finishes has written its folder: list it for replay.
  const runState = frame?.state;
  useEffect(() => {
    if (live && runState === "finished") refresh();
  }, [live, runState, refresh]);

  hook.mode = live ? "live" : replay ? "replay" : "none";
  hook.runId = live?.id ?? null;
  hook.events = source?.events() ?? [];
  hook.paused = live?.paused ?? null;
  hook.selected = selected;
  hook.operator = header?.operator ?? null;
  hook.wires = live?.lastWires ?? {};

  const control = (a: api.ControlAction, v?: number) => {
    if (live) api.control(live.id, a, v).catch((e) => setProblem({ message: String(e.message ?? e), diagnostics: [] }));
  };
  const addBreakpoint = async (bp: { wire: string; condition: BreakCondition; value?: number }) => {
    if (!live || !selected) return;
    try {
      const r = await api.addBreakpoint(live.id, { robot: selected, ...bp });
      setBreakpoints(r.breakpoints);
      setProblem(null);
    } catch (e) {
      setProblem({ message: `Breakpoint not set: ${(e as Error).message}`, diagnostics: [] });
    }
  };
  const removeBreakpoint = (index: number) => {
    if (!live) return;
    api
      .removeBreakpoint(live.id, index)
      .then(() => api.listBreakpoints(live.id))
      .then(setBreakpoints)
      .catch((e) => setProblem({ message: `Breakpoint not removed: ${(e as Error).message}`, diagnostics: [] }));
  };
  const hitWire = live?.paused?.reason === "breakpoint" && live.paused.robot === selected ? (live.paused.wire ?? null) : null;

  return (
    <div className={`app${inlined ? " report" : ""}${tab ? " editing" : ""}`}>
      <header className="top">
        <span className="logo">Formica Studio</span>
        <span className="what">{header ? `${replay ? "replay of " + replay.rec.name : "run " + (live?.id ?? "") + " of " + header.scenario}` : inlined ? "" : "pick a scenario on the left to run it, or a recorded run to replay it"}</span>
        {live?.error && <span className="error inline">{live.error}</span>}
      </header>
      {!inlined && (
        <aside className="left">
          <ProjectPanel
            project={project}
            error={error}
            runFolders={runFolders}
            active={active}
            onScenario={startRun}
            onDiagram={(f) => openTab(f.path)}
            onReadme={openTab}
            onRunFolder={(d) => void openReplay(d)}
            onRefresh={refresh}
          />
        </aside>
      )}
      <main className="centre">
        {!inlined && <TabBar tabs={tabs} active={tab} dirty={dirty} onActive={setTab} onNew={() => setCreating(true)} onClose={(t) => {
          setTabs((x) => x.filter((y) => y !== t));
          setTab((a) => (a === t ? "" : a));
        }} />}
        {tabs.map((t) => (
          <div key={t} className="editor-tab" style={{ display: tab === t ? "flex" : "none" }}>
            {t.endsWith(".md") ? <Readme path={t} onOpen={openTab} diagrams={diagramPaths} onRun={runFromReadme} /> : <Editor path={t} active={tab === t} onOpen={openTab} onDirty={onDirty} live={live && live.finished === null ? { runId: live.id, uses: runFiles.has(t) || [...runFiles].some((f) => dirname(f) && t.startsWith(dirname(f) + "/")) } : null} />}
          </div>
        ))}
        {creating && <NewDiagram onCancel={() => setCreating(false)} onDone={(p) => {
          setCreating(false);
          refresh();
          openTab(p);
        }} />}
        <div className="world-tab" style={{ display: tab ? "none" : "flex" }}>
        <div className="toolbar">
          {live && <LiveControls run={live} onControl={control} />}
          {replay && <ReplayControls run={replay} onChange={() => redraw((n) => n + 1)} />}
          {source && <ViewButtons mode={mode} onMode={setMode} canFollow={!!selected} />}
        </div>
        {problem && (
          <div className="problem" data-testid="problem">
            <b>{problem.message}</b>
            <DiagnosticList list={problem.diagnostics} />
          </div>
        )}
        <div className="world-box">
          {source ? (
            <WorldCanvas source={source} selected={selected} onSelect={select} mode={mode} onMode={setMode} />
          ) : (
            <div className="empty">{inlined ? "loading…" : "No run open. Click a scenario (▶) to run it live, or a recorded run (▷) to replay it."}</div>
          )}
        </div>
        <EventsLog events={source?.events() ?? []} />
        </div>
      </main>
      <aside className="right">
        {header && <RobotList header={header} frame={frame} selected={selected} onSelect={select} />}
        {live && header?.operator?.live && <OperatorPanel op={header.operator} send={(i) => api.sendOperator(live.id, i).catch(() => undefined)} />}
        {live?.paused && <PausedBanner paused={live.paused} />}
        <DiagramPanel
          diagram={diagram.path}
          error={diagram.error}
          values={() => live?.lastWires ?? {}}
          series={() => live?.series ?? emptySeries}
          plotted={plotted}
          setPlotted={(k) => {
            setPlotted(k);
            live?.series.forEach((_, key) => !k.includes(key) && live.unwatch(key));
            k.forEach((key) => live?.watch(key));
          }}
          selectedWire={selectedWire}
          hitWire={hitWire}
          setSelectedWire={setSelectedWire}
          onBlock={(path, b) => setTuned({ path, ...b })}
        />
        {live && selected && !live.finished && (
          <TunePanel runId={live.id} robot={selected} diagram={robotFile(selected)} block={tuned} />
        )}
        {live && diagram.path && <BreakpointForm wire={selectedWire} probes={diagram.probes} list={breakpoints} onAdd={addBreakpoint} onRemove={removeBreakpoint} enabled={!!selected} />}
        {replay?.rec.summary && <Summary s={replay.rec.summary} />}
        {live?.finished?.summary && <Summary s={live.finished.summary} />}
      </aside>
    </div>
  );
}

function Summary({ s }: { s: Record<string, unknown> }) {
  const fe = (s.formation_error ?? {}) as Record<string, unknown>;
  const mc = (s.min_clearance ?? {}) as Record<string, unknown>;
  const n = (v: unknown, d = 3) => (typeof v === "number" ? v.toFixed(d) : "–");
  return (
    <div className="summary" data-testid="summary">
      <h4>Summary</h4>
      <table>
        <tbody>
          <tr><td>duration</td><td>{n(s.duration, 1)} s{s.stopped_early ? " (stopped early)" : ""}</td></tr>
          <tr><td>collisions</td><td>{String(s.collisions ?? "–")}</td></tr>
          <tr><td>min clearance</td><td>{n(mc.overall)} m</td></tr>
          <tr><td>formation error RMS / max</td><td>{n(fe.rms)} / {n(fe.max)} m</td></tr>
          <tr><td>faults</td><td>{String(s.faults ?? "–")}</td></tr>
          <tr><td>real-time factor</td><td>{n(s.real_time_factor, 1)}</td></tr>
        </tbody>
      </table>
    </div>
  );
}
