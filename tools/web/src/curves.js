// The run's curves over its span (uPlot), from the job's timeseries.csv as `umbra run` writes it
// (docs/cli.md's columns): each panel's lit fraction, lit area, incidence and power, the state of
// charge when the run has one. The charts share one cursor; a click picks that time (the 3D view
// goes there) and a line marks the time shown.

import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const PALETTE = ['#50a0ff', '#ffb347', '#7ad67a', '#e377c2', '#17becf', '#bcbd22', '#ff6b6b', '#9d8cff'];

/// [{header: [...]} rows as objects] of a CSV text (no quoted fields in the run's files).
export function parseCsv(text) {
  const lines = text.split('\n').filter((l) => l.length > 0);
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => {
    const f = l.split(',');
    const row = {};
    header.forEach((h, k) => { row[h] = f[k]; });
    return row;
  });
  return { header, rows };
}

/// The series of one spacecraft: times (unix s, from time_utc), t_s, and per panel per column.
export function seriesOf(csv, spacecraft) {
  const rows = csv.rows.filter((r) => !spacecraft || r.spacecraft === spacecraft);
  const panels = [];
  const times = [];
  const ts = [];
  const byPanel = new Map();
  const sunlit = [];
  for (const r of rows) {
    if (!byPanel.has(r.panel)) {
      byPanel.set(r.panel, []);
      panels.push(r.panel);
    }
    const list = byPanel.get(r.panel);
    list.push(r);
    if (r.panel === panels[0]) {
      times.push(Date.parse(r.time_utc) / 1000);
      ts.push(Number(r.t_s));
      sunlit.push(Number(r.sunlit_fraction));
    }
  }
  const column = (name) => panels.map((p) => byPanel.get(p).map((r) => (r[name] === '' || r[name] === undefined ? null : Number(r[name]))));
  const soc = csv.header.find((h) => /(^|_)soc($|_)|state_of_charge/.test(h));
  return {
    panels, times, ts, sunlit,
    lit_fraction: column('lit_fraction'),
    lit_area: column('lit_area_m2'),
    incidence: column('sun_panel_incidence_deg'),
    hinge: column('hinge_deg'),
    power: csv.header.includes('power_w') ? column('power_w') : null,
    soc: soc ? column(soc)[0] : null,
  };
}

export class Curves {
  constructor(root, onPick) {
    this.root = root;
    this.onPick = onPick;
    this.plots = [];
    this.marker = null;
    new ResizeObserver(() => this.resize()).observe(root);
  }

  clear(message) {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.root.replaceChildren();
    if (message) {
      const m = document.createElement('div');
      m.className = 'muted placeholder';
      m.textContent = message;
      this.root.append(m);
    }
  }

  /// Draws `s` (seriesOf); returns the number of charts.
  show(s) {
    this.clear();
    this.series = s;
    const charts = [
      { title: 'Lit fraction', unit: '', data: s.lit_fraction, range: [0, 1.02], extra: { label: 'sunlit (Earth)', values: s.sunlit, dash: [4, 4] } },
      { title: 'Lit area', unit: 'm²', data: s.lit_area },
      { title: 'Sun incidence', unit: '°', data: s.incidence, range: atLeast(10) },
    ];
    if (s.hinge.some((p) => p.some((v) => v !== null && v !== 0))) charts.push({ title: 'Hinge angle', unit: '°', data: s.hinge });
    if (s.power && s.power.some((p) => p.some((v) => v !== null))) {
      const total = s.times.map((_, k) => s.power.reduce((a, p) => a + (p[k] ?? 0), 0));
      charts.push({ title: 'Power', unit: 'W', data: s.power, extra: { label: 'total', values: total, dash: [] , colour: '#ffffff' } });
    }
    if (s.soc && s.soc.some((v) => v !== null)) charts.push({ title: 'State of charge', unit: '', data: [s.soc], names: ['battery'], range: [0, 1] });

    const sync = uPlot.sync(`umbra-${Math.random()}`);
    const span = s.times.length ? s.times[s.times.length - 1] - s.times[0] : 0;
    // UTC on the axis, with the date when the run is longer than a day.
    const tick = (t) => new Date(t * 1000).toISOString().slice(span > 86400 ? 5 : 11, 16).replace('T', ' ');
    for (const c of charts) {
      const box = document.createElement('div');
      box.className = 'chart';
      box.dataset.chart = c.title;
      this.root.append(box);
      const width = chartWidth(box);
      const names = c.names ?? s.panels;
      const series = [{ label: 'time (UTC)', value: (u, t) => (t == null ? '–' : new Date(t * 1000).toISOString().slice(0, 19).replace('T', ' ')) }];
      const data = [s.times];
      c.data.forEach((values, k) => {
        series.push({ label: names[k], stroke: PALETTE[k % PALETTE.length], width: 1.5, spanGaps: false,
          value: (u, v) => (v == null ? '–' : `${v.toFixed(c.unit === 'm²' ? 3 : c.unit === '' ? 4 : 1)}${c.unit ? ' ' + c.unit : ''}`) });
        data.push(values);
      });
      if (c.extra) {
        series.push({ label: c.extra.label, stroke: c.extra.colour ?? '#aaaaaa', width: 1, dash: c.extra.dash });
        data.push(c.extra.values);
      }
      const opts = {
        title: c.unit ? `${c.title} [${c.unit}]` : c.title,
        width,
        height: CHART_HEIGHT,
        tzDate: (t) => uPlot.tzDate(new Date(t * 1000), 'Etc/UTC'),
        cursor: { sync: { key: sync.key }, drag: { x: true, y: false } },
        scales: { x: { time: true }, y: c.range ? { range: c.range } : {} },
        axes: [
          { stroke: '#9aa4b5', grid: { stroke: '#222a38' }, ticks: { stroke: '#222a38' }, values: (u, splits) => splits.map(tick) },
          { stroke: '#9aa4b5', grid: { stroke: '#222a38' }, ticks: { stroke: '#222a38' }, size: 56 },
        ],
        series,
        hooks: { draw: [(u) => this.drawMarker(u)] },
      };
      const plot = new uPlot(opts, data, box);
      this.listen(plot);
      this.plots.push(plot);
    }
    return charts.length;
  }

  // A click (no drag: a drag zooms) picks the time under the mouse. Listened for on the chart's
  // root in the capture phase: uPlot's cursor points sit under the mouse and take its events.
  listen(plot) {
    let down = null;
    plot.root.addEventListener('mousedown', (e) => { down = [e.clientX, e.clientY]; }, true);
    plot.root.addEventListener('mouseup', (e) => {
      const rect = plot.over.getBoundingClientRect();
      const inside = e.clientX >= rect.left && e.clientX <= rect.right && e.clientY >= rect.top && e.clientY <= rect.bottom;
      const click = down && Math.hypot(e.clientX - down[0], e.clientY - down[1]) <= 3;
      down = null;
      if (!inside || !click) return;
      const k = nearest(this.series.times, plot.posToVal(e.clientX - rect.left, 'x'));
      if (k >= 0) this.onPick(this.series.ts[k], k);
    }, true);
  }

  /// Marks the time `t_s` (seconds since the epoch) on every chart.
  mark(t_s) {
    if (!this.series) return;
    const k = nearest(this.series.ts, t_s);
    this.marker = k >= 0 ? this.series.times[k] : null;
    for (const p of this.plots) p.redraw(false, false);
  }

  drawMarker(u) {
    if (this.marker == null) return;
    const x = u.valToPos(this.marker, 'x', true);
    if (!(x >= u.bbox.left && x <= u.bbox.left + u.bbox.width)) return;
    const ctx = u.ctx;
    ctx.save();
    ctx.setLineDash([]);
    ctx.strokeStyle = '#ffd34d';
    ctx.lineWidth = 1.5 * devicePixelRatio;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  }

  resize() {
    for (const p of this.plots) {
      const width = chartWidth(p.root.parentElement);
      if (Math.abs(p.width - width) > 2) p.setSize({ width, height: CHART_HEIGHT });
    }
  }
}

const CHART_HEIGHT = 150;

// A y range at least `span` wide around the data: a near-constant series (a tracking panel's
// incidence) is drawn flat, not as its last digits magnified.
function atLeast(span) {
  return (u, min, max) => {
    if (min == null || max == null) return [0, span];
    if (max - min >= span) return [min, max];
    const mid = (min + max) / 2;
    return [mid - span / 2, mid + span / 2];
  };
}

function chartWidth(box) { return Math.max(200, Math.floor(box.clientWidth)); }

function nearest(values, x) {
  let best = -1;
  let d = Infinity;
  values.forEach((v, k) => {
    const e = Math.abs(v - x);
    if (e < d) { d = e; best = k; }
  });
  return best;
}
