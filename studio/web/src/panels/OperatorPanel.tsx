// The live operator (a scenario with "operator": {"live": true}): the keyboard (arrows or
// WASD), the paper's buttons, and a gamepad through the Gamepad API. The axes are the
// paper scenario's: forward in m/s (1 = 1 m/s), turn with +1 a full LEFT turn.
import { useEffect, useRef, useState } from "react";
import type { OperatorInput } from "../api";
import { kDrivingKeys, keyAxes, stickAxis } from "../operator";
import type { OperatorInfo } from "../types";

function typing(e: KeyboardEvent) {
  const t = e.target as HTMLElement | null;
  return !!t && (t.tagName === "INPUT" || t.tagName === "SELECT" || t.tagName === "TEXTAREA");
}

function useKeyboardAxes(send: (axes: { forward: number; turn: number }) => void) {
  useEffect(() => {
    const down = new Set<string>();
    let last = "";
    const update = (e: KeyboardEvent) => {
      const axes = keyAxes(down, e.shiftKey);
      const s = JSON.stringify(axes);
      if (s !== last) {
        last = s;
        send(axes);
      }
    };
    const onDown = (e: KeyboardEvent) => {
      const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
      if (typing(e) || !kDrivingKeys.has(key)) return;
      e.preventDefault();
      down.add(key);
      update(e);
    };
    const onUp = (e: KeyboardEvent) => {
      const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
      if (!kDrivingKeys.has(key)) return;
      down.delete(key);
      update(e);
    };
    const onBlur = () => {
      down.clear();
      if (last !== "" && last !== JSON.stringify({ forward: 0, turn: 0 })) send({ forward: 0, turn: 0 });
      last = JSON.stringify({ forward: 0, turn: 0 });
    };
    window.addEventListener("keydown", onDown);
    window.addEventListener("keyup", onUp);
    window.addEventListener("blur", onBlur);
    return () => {
      window.removeEventListener("keydown", onDown);
      window.removeEventListener("keyup", onUp);
      window.removeEventListener("blur", onBlur);
    };
  }, [send]);
}

/** Polls the first connected gamepad: left stick up = forward, left = turn left; its
 *  first buttons are the operator's buttons in order. */
function useGamepad(buttons: string[], send: (input: OperatorInput) => void): string | null {
  const [name, setName] = useState<string | null>(null);
  useEffect(() => {
    let raf = 0;
    let last = "";
    const poll = () => {
      raf = requestAnimationFrame(poll);
      const pad = (navigator.getGamepads?.() ?? []).find((g) => g);
      setName(pad ? pad.id : null);
      if (!pad) return;
      const input: OperatorInput = {
        axes: { forward: stickAxis(pad.axes[1]), turn: stickAxis(pad.axes[0]) },
        buttons: Object.fromEntries(buttons.map((b, i) => [b, !!pad.buttons[i]?.pressed])),
      };
      const s = JSON.stringify(input);
      if (s !== last) {
        last = s;
        send(input);
      }
    };
    raf = requestAnimationFrame(poll);
    return () => cancelAnimationFrame(raf);
  }, [buttons, send]);
  return name;
}

export function OperatorPanel({ op, send }: { op: OperatorInfo; send(input: OperatorInput): void }) {
  const [axes, setAxes] = useState({ forward: 0, turn: 0 });
  const sendRef = useRef(send);
  sendRef.current = send;
  const [onAxes] = useState(() => (a: { forward: number; turn: number }) => {
    setAxes(a);
    sendRef.current({ axes: a });
  });
  const [onInput] = useState(() => (i: OperatorInput) => sendRef.current(i));
  useKeyboardAxes(onAxes);
  const pad = useGamepad(op.buttons, onInput);
  const press = (b: string, v: boolean) => send({ buttons: { [b]: v } });
  return (
    <div className="operator" data-testid="operator">
      <h3>
        Operator of <b>{op.robot}</b> <span className="hint">live</span>
      </h3>
      <div className="hint">Arrows or WASD drive (Shift: full stick){pad ? ` · gamepad: ${pad}` : " · connect a gamepad to use it"}</div>
      <div className="axes">
        forward <b data-testid="axis-forward">{axes.forward.toFixed(2)}</b> · turn <b data-testid="axis-turn">{axes.turn.toFixed(2)}</b>
      </div>
      <div className="op-buttons">
        {op.buttons.map((b) => (
          <button
            key={b}
            data-button={b}
            onPointerDown={() => press(b, true)}
            onPointerUp={() => press(b, false)}
            onPointerLeave={(e) => e.buttons && press(b, false)}
          >
            {b}
          </button>
        ))}
      </div>
    </div>
  );
}
