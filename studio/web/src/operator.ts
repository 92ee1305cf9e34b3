// The live operator's axes, as the paper scenario's timeline gives them: forward in m/s
// (1 = 1 m/s), turn with +1 a full LEFT turn (headings grow to the left, docs/world.md).

/** Keyboard axes: a key gives half the range (the paper's 0.5 m/s), Shift the full one. */
export function keyAxes(down: Set<string>, shift: boolean): { forward: number; turn: number } {
  const k = shift ? 1 : 0.5;
  const has = (...keys: string[]) => keys.some((x) => down.has(x));
  const forward = (has("ArrowUp", "w") ? 1 : 0) - (has("ArrowDown", "s") ? 1 : 0);
  const turn = (has("ArrowLeft", "a") ? 1 : 0) - (has("ArrowRight", "d") ? 1 : 0);
  return { forward: forward * k, turn: turn * k };
}

export const kDrivingKeys = new Set(["ArrowUp", "ArrowDown", "ArrowLeft", "ArrowRight", "w", "a", "s", "d"]);

/** A gamepad stick's axis (-1 up or left .. +1 down or right) as an operator axis: up is
 *  forward, left is a left turn; a dead zone of 0.1 and steps of 0.05, so that a resting
 *  stick sends nothing. */
export function stickAxis(v: number | undefined): number {
  const x = -(v ?? 0);
  return Math.abs(x) < 0.1 ? 0 : Math.round(x * 20) / 20;
}
