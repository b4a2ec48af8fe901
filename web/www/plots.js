// Time series of speed (measured and setpoint) and lateral error over the last 60 s (uPlot).
import uPlot from './vendor/uplot/uPlot.esm.js';

const WINDOW_S = 60;

class Series {
  constructor(el, series) {
    this.data = [[], ...series.map(() => [])];
    this.plot = new uPlot({
      width: el.clientWidth || 320, height: 120, legend: { show: true },
      scales: { x: { time: false } },
      axes: [{ stroke: '#8b95a3', grid: { stroke: '#252b33' } },
             { stroke: '#8b95a3', grid: { stroke: '#252b33' }, size: 40 }],
      series: [{ label: 't [s]' }, ...series],
    }, this.data, el);
    this.dirty = false;
  }

  push(t, values) {
    this.data[0].push(t);
    values.forEach((v, i) => this.data[i + 1].push(v));
    while (this.data[0].length && this.data[0][0] < t - WINDOW_S) this.data.forEach((d) => d.shift());
    this.dirty = true;
  }

  redraw() {
    if (!this.dirty) return;
    this.dirty = false;
    this.plot.setData(this.data);
  }
}

export class Plots {
  constructor(speedEl, lateralEl) {
    this.speed = new Series(speedEl, [{ label: 'speed', stroke: '#3b82f6', width: 2 },
                                      { label: 'setpoint', stroke: '#94a3b8', dash: [4, 4] }]);
    this.lateral = new Series(lateralEl, [{ label: 'lateral', stroke: '#ef4444', width: 2 }]);
    this.t0 = null;
    setInterval(() => { this.speed.redraw(); this.lateral.redraw(); }, 250);  // 4 Hz redraw
  }

  add(state) {
    if (this.t0 === null) this.t0 = state.t_s;
    const t = state.t_s - this.t0;
    this.speed.push(t, [state.speed_mps, state.speed_setpoint_mps]);
    this.lateral.push(t, [state.lateral_error_m]);
  }
}
