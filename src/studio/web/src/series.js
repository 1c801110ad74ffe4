// The client's copy of the recorded samples: one time column and one column per variable,
// all of the same length so that the plots can take them as they are. The server's frames
// carry only what happened since the previous frame; its `history` message replaces
// everything (after a load, a reset or a change of the watched set).

/** Past this many points, every other point is dropped, so memory and drawing stay bounded. */
export const MAX_POINTS = 8192;

export class SeriesStore {
  constructor(maxPoints = MAX_POINTS) {
    this.maxPoints = maxPoints;
    this.clear();
  }

  clear() {
    this.time = [];
    this.columns = new Map();
    // Bumped on every change, so that views can tell whether they need to redraw. Never
    // reset: a view that drew version n of the old data must not skip version n of the new.
    this.version = (this.version ?? 0) + 1;
    // Bumped when the data was replaced or thinned (not just appended to).
    this.epoch = (this.epoch ?? 0) + 1;
  }

  get length() {
    return this.time.length;
  }

  /** The column of a variable, or undefined when the server has sent none. */
  column(name) {
    return this.columns.get(name);
  }

  /** The last value of a variable, or undefined. */
  last(name) {
    const c = this.columns.get(name);
    return c && c.length ? c[c.length - 1] : undefined;
  }

  /** Replaces everything with a history message's samples. */
  replace(samples) {
    this.clear();
    this.epoch += 1;
    this.append(samples);
  }

  /** Appends a frame's samples: `{time: [...], name: [...], ...}`. */
  append(samples) {
    if (!samples || !Array.isArray(samples.time) || samples.time.length === 0) return;
    const n = samples.time.length;
    const before = this.time.length;
    for (const t of samples.time) this.time.push(t);
    // A variable new to the store gets a column padded with gaps for the earlier points.
    for (const [name, values] of Object.entries(samples)) {
      if (name === 'time' || !Array.isArray(values)) continue;
      let col = this.columns.get(name);
      if (!col) {
        col = new Array(before).fill(null);
        this.columns.set(name, col);
      }
      for (let i = 0; i < n; i++) col.push(toNumber(values[i]));
    }
    // A column the frame did not carry (no longer watched) is padded, to keep alignment.
    for (const col of this.columns.values()) {
      while (col.length < this.time.length) col.push(null);
    }
    if (this.time.length > this.maxPoints) this.thin();
    this.version += 1;
  }

  /** Keeps every other point (and always the newest one). */
  thin() {
    const keep = (arr) => {
      const out = [];
      const last = arr.length - 1;
      // Walk back from the newest point so that it is kept.
      for (let i = last % 2; i <= last; i += 2) out.push(arr[i]);
      return out;
    };
    this.time = keep(this.time);
    for (const [name, col] of this.columns) this.columns.set(name, keep(col));
    this.epoch += 1;
  }
}

// Booleans come as true/false; the plots want numbers. Missing values stay gaps.
function toNumber(v) {
  if (v === true) return 1;
  if (v === false) return 0;
  if (typeof v === 'number') return v;
  return null;
}
