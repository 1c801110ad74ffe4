// The live plots: thin wrappers around uPlot that take their data from the SeriesStore and
// redraw only when the store changed since their last draw (main.js calls draw() from a
// requestAnimationFrame callback, so at most once per frame).

import uPlot from 'uplot';

export const PALETTE = [
  '#1f6fb2', '#d9480f', '#2b8a3e', '#9c36b5', '#e8590c', '#0b7285',
  '#c2255c', '#5c940d', '#364fc7', '#a61e4d', '#087f5b', '#862e9c',
  '#e67700', '#1864ab', '#495057', '#f03e3e',
];

export class LivePlot {
  /**
   * @param {HTMLElement} figure   the <figure> holding a `.plot-area`; gets data-points
   * @param {SeriesStore} store
   */
  constructor(figure, store) {
    this.figure = figure;
    this.area = figure.querySelector('.plot-area');
    this.store = store;
    this.uplot = null;
    this.series = [];
    this.drawnVersion = -1;
    this.height = 170;
    // The plot follows its box's width (the column can grow and shrink with the window).
    this.resizeObserver = new ResizeObserver(() => this.fitWidth());
    this.resizeObserver.observe(this.area);
  }

  /**
   * Sets what the plot shows: `[{name, label, factor, offset, unit}]`, each a column of the
   * store times `factor` plus `offset` (the display unit's conversion). Rebuilds the uPlot instance.
   */
  configure(series, yLabel) {
    this.series = series;
    this.yLabel = yLabel;
    if (this.uplot) {
      this.uplot.destroy();
      this.uplot = null;
    }
    this.figure.hidden = false;
    const width = Math.max(200, Math.floor(this.area.clientWidth || 400));
    const opts = {
      width,
      height: this.height,
      // The x axis is simulated time in seconds, not a calendar date.
      scales: { x: { time: false } },
      // The legend names the series; values under the cursor would only flicker while running.
      legend: { show: true, live: false },
      cursor: { drag: { x: false, y: false } },
      axes: [
        { label: 'time (s)', size: 36, labelSize: 16, gap: 2 },
        { label: yLabel || '', size: 52, labelSize: 16, gap: 2 },
      ],
      series: [
        { label: 't (s)', value: (u, v) => (v == null ? '–' : v.toFixed(1)) },
        ...series.map((s, i) => ({
          label: s.unit ? `${s.label} (${s.unit})` : s.label,
          stroke: s.color || PALETTE[i % PALETTE.length],
          width: 1.5,
          spanGaps: false,
          points: { show: false },
          value: (u, v) => (v == null ? '–' : v.toFixed(3)),
        })),
      ],
    };
    this.uplot = new uPlot(opts, this.data(), this.area);
    this.drawnVersion = this.store.version;
    this.figure.dataset.points = String(this.store.length);
  }

  hide() {
    if (this.uplot) {
      this.uplot.destroy();
      this.uplot = null;
    }
    this.series = [];
    this.figure.hidden = true;
    this.figure.dataset.points = '0';
  }

  data() {
    const time = this.store.time;
    const cols = this.series.map((s) => {
      const col = this.store.column(s.name);
      if (!col) return new Array(time.length).fill(null);
      if (s.factor === 1 && !s.offset) return col;
      const offset = s.offset || 0;
      return col.map((v) => (v == null ? null : v * s.factor + offset));
    });
    return [time, ...cols];
  }

  /** Redraws when the store changed since the last draw. */
  draw() {
    if (!this.uplot || this.drawnVersion === this.store.version) return;
    this.drawnVersion = this.store.version;
    this.uplot.setData(this.data());
    this.figure.dataset.points = String(this.store.length);
  }

  fitWidth() {
    if (!this.uplot) return;
    const width = Math.max(200, Math.floor(this.area.clientWidth));
    if (width !== this.uplot.width) this.uplot.setSize({ width, height: this.height });
  }
}
