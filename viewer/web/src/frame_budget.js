// Holds the frame rate while the view moves by trading detail for time, as point-cloud viewers
// do (a point budget): the cells' point budget follows the measured frame interval towards
// the target, and once the view rests a frame at the still budget refines the picture.
// A software renderer (headless Chromium's SwiftShader) pays about 1.5 us a point, so a fixed
// budget that suits a close wall is too much for a long corridor and the other way round.
export const TARGET_FPS = 30;
const MIN_POINTS = 4000;
const MOVING_MAX_POINTS = 60000;
const STILL_POINTS = 200000;
const GAP_MS = 250;  // a longer pause between frames: not one movement (the interval says nothing)

export class FrameBudget {
  constructor(cells, targetFps = TARGET_FPS) {
    this.cells = cells;
    this.targetMs = 1000 / targetFps;
    this.moving = MOVING_MAX_POINTS / 3;  // the budget while moving; learnt frame by frame
    this.lastFrame = null;
    this.fixed = null;
    this.late = 0;
    this.onTime = 0;
  }

  // Before drawing a frame of a movement at time `now` [ms]: sets the budget from the intervals
  // between such frames. The browser shows frames at its refresh (60 Hz), so intervals come in
  // steps of 16.7 ms, and at 30 fps a frame that overruns waits for the next step (50 ms).
  // A little down after a late frame (it may be a hiccup: a shader compiled, a chunk
  // uploaded), in proportion after two running; up a little after 30 frames on time, more when
  // frames come at twice the target's rate.
  moveFrame(now) {
    if (!this.cells) return;
    if (this.fixed !== null) { this.cells.pointBudget = this.fixed; return; }
    const interval = this.lastFrame === null ? null : now - this.lastFrame;
    this.lastFrame = now;
    if (interval !== null && interval < GAP_MS) {
      const ratio = this.targetMs / interval;
      let factor = 1;
      if (ratio < 0.8) {
        this.onTime = 0;
        if (++this.late >= 2) factor = Math.max(ratio, 0.7);
        else factor = 0.9;
      } else {
        this.late = 0;
        if (ratio > 1.4) factor = 1.05;
        else if (++this.onTime >= 30) { factor = 1.03; this.onTime = 0; }
      }
      this.moving = Math.min(Math.max(this.moving * factor, MIN_POINTS), MOVING_MAX_POINTS);
    }
    this.cells.pointBudget = this.moving;
  }

  // Before a frame drawn at rest (the movement over): the full still budget.
  stillFrame() {
    this.lastFrame = null;
    if (this.cells) this.cells.pointBudget = STILL_POINTS;
  }

  // A fixed budget while moving (a number; for measurements), or null: the adaptive one.
  fix(points) {
    this.fixed = points;
    this.lastFrame = null;
  }
}
