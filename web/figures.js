// Draws a sphbim report (the JSON of `sphbim report --json` and GET /v1/sweeps/{id}/report)
// with Plotly: the paper's Fig. 2, Fig. 3, Fig. 4 and Table I, error against run time and
// against interactions with their Pareto fronts, and the cost model against its measurements.
// Shared by the server's page (app.js) and the static page of `sphbim report --html`.
//
// After drawing, the element #figure-status holds JSON for tests:
//   {"state": "drawn", "figures": {id: {"traces": n, "points": [per trace]}},
//    "expected": {id: n}, "errors": [...]}
// Errors of the page (window errors, rejected promises, console.error) are collected from the
// moment this file loads.
(function (global) {
  'use strict';

  const errors = [];
  global.addEventListener('error', (e) => errors.push(String(e.message || e)));
  global.addEventListener('unhandledrejection', (e) => errors.push('unhandled: ' + String(e.reason)));
  const consoleError = console.error.bind(console);
  console.error = (...args) => {
    errors.push(args.map(String).join(' '));
    consoleError(...args);
  };

  const COLORS = { fluid: '#1f77b4', boundary: '#d62728', total: '#2ca02c' };
  const MEASURE_COLORS = { bound: '#2ca02c', wall: '#1f77b4', max_probe: '#ff7f0e', disorder_rms: '#9467bd' };
  const LOG = { type: 'log', exponentformat: 'power' };

  // --- helpers ------------------------------------------------------------------------------
  function el(tag, attributes, text) {
    const node = document.createElement(tag);
    Object.entries(attributes || {}).forEach(([k, v]) => node.setAttribute(k, v));
    if (text !== undefined) node.textContent = text;
    return node;
  }
  function fmt(x, digits) {
    return x === null || x === undefined || Number.isNaN(x) ? '—' : Number(x).toPrecision(digits || 3);
  }
  function us(seconds) {
    return seconds === null || seconds === undefined ? '—' : fmt(seconds * 1e6) + ' µs';
  }
  function pick(array, positions) {
    return positions.map((p) => array[p]);
  }
  function layout(title, xaxis, yaxis, extra) {
    return Object.assign({ title: { text: title }, xaxis: xaxis, yaxis: yaxis,
                           margin: { t: 50, r: 20, b: 50, l: 70 }, legend: { orientation: 'h', y: -0.2 } },
                         extra || {});
  }
  function axis(title, base) {
    return Object.assign({ title: { text: title } }, base || {});
  }

  // --- the figures: each returns {traces, layout} -----------------------------------------------
  function fig2(report) {
    const f = report.figures.fig2;
    if (!f) return null;
    const line = (name, y, color, dashed) => ({
      type: 'scatter', mode: 'lines+markers', name: name, x: f.d_over_R, y: y,
      line: { color: color, dash: dashed ? 'dash' : 'solid' }, marker: { size: 4 } });
    return {
      traces: [
        line('⟨∇φ⟩^Ω (fluid)', f.fluid_exact, COLORS.fluid, false),
        line('fluid, particles', f.fluid_discrete, COLORS.fluid, true),
        line('⟨∇φ⟩^∂Ω (boundary)', f.boundary_exact, COLORS.boundary, false),
        line('boundary, faces', f.boundary_discrete, COLORS.boundary, true),
        line('⟨∇φ⟩ (total)', f.total_exact, COLORS.total, false),
        line('total, discrete', f.total_discrete, COLORS.total, true),
      ],
      layout: layout('Fig. 2 — terms along the probe line, R/dx = ' + fmt(f.R_over_dx) +
                     ', R/dl = ' + fmt(f.R_over_dl), axis('d/R'), axis('component along n = e_x')),
    };
  }

  function fig3(report) {
    const f = report.figures.fig3;
    const at = report.wall_probe.name;
    const traces = [];
    const series = (s, key, name, color) => {
      traces.push({ type: 'scatter', mode: 'markers', name: name + ' ' + at, x: s[key], y: s.E,
                    marker: { color: color } });
      if (s.fit_line) {
        traces.push({ type: 'scatter', mode: 'lines', name: name + ' fit: order ' + fmt(s.order, 3),
                      x: s.fit_line[key], y: s.fit_line.E, line: { color: color, dash: 'dash' } });
      }
    };
    series(f.E_dx, 'R_over_dx', 'E_dx vs R/dx', COLORS.fluid);
    series(f.E_dl, 'R_over_dl', 'E_dl vs R/dl', COLORS.boundary);
    return { traces: traces,
             layout: layout('Fig. 3 — convergence of E_dx and E_dl ' + at,
                            axis('R/dx, R/dl', LOG), axis('relative error', LOG)) };
  }

  function fig4(report) {
    const f = report.figures.fig4;
    const z = f.log10_abs_E_discr;
    let lo = Infinity, hi = -Infinity;
    z.forEach((row) => row.forEach((v) => { if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }));
    const ticks = [];
    for (let k = Math.ceil(lo); k <= Math.floor(hi); ++k) ticks.push(k);
    // The paper's Table I holds for the paper's scene only: elsewhere the report gives none.
    const paper = f.paper_table1
      ? [{ type: 'scatter', mode: 'markers', name: 'Table I (paper)', x: f.paper_table1.R_over_dx,
           y: f.paper_table1.R_over_dl, marker: { color: 'red', symbol: 'x', size: 9 } }]
      : [];
    return {
      traces: [
        { type: 'heatmap', name: '|E_discr|', x: f.R_over_dx, y: f.R_over_dl, z: z, colorscale: 'Viridis',
          colorbar: { title: { text: '|E_discr|' }, tickvals: ticks, ticktext: ticks.map((k) => '1e' + k) },
          hovertemplate: 'R/dx %{x}<br>R/dl %{y}<br>log10|E_discr| %{z:.2f}<extra></extra>' },
        { type: 'scatter', mode: 'lines', name: 'Table I match (this engine)', x: f.table1_curve.R_over_dx,
          y: f.table1_curve.R_over_dl, line: { color: 'white', width: 3 } },
      ].concat(paper),
      layout: layout('Fig. 4 — E_discr ' + report.wall_probe.name + ' over (R/dx, R/dl), log colour scale',
                     axis('R/dx', LOG), axis('R/dl', LOG)),
    };
  }

  function table1(report) {
    const rows = report.table1;
    const col = (key, digits) => rows.map((r) => fmt(r[key], digits));
    // A polygon's faces change only in steps: what the solver found is the faces of a step.
    const used = rows.map((r) => (r.faces_used
      ? r.faces_used.map((f) => f.faces + ' on segment ' + f.segment + ' (R/dl ' + fmt(f.R_over_dl_used, 4) + ')').join('; ')
      : ''));
    const headers = ['R/dx'];
    const values = [col('R_over_dx')];
    if (report.paper_scene) headers.push('R/dl (paper)'), values.push(col('paper_R_over_dl'));
    headers.push('R/dl (this engine)'), values.push(col('R_over_dl', 4));
    if (report.paper_scene) headers.push('dl/dx (paper)'), values.push(col('paper_dl_over_dx'));
    headers.push('dl/dx (this engine)'), values.push(col('dl_over_dx', 4));
    if (used.some((u) => u)) headers.push('faces used'), values.push(used);
    return {
      traces: [{
        type: 'table',
        header: { values: headers, fill: { color: '#e8eef7' } },
        cells: { values: values },
      }],
      layout: { title: { text: 'Table I — R/dl making the two quadrature errors equal ' + report.wall_probe.name +
                               (report.paper_scene ? '' : ' (not the paper\'s scene: no paper values)') },
                margin: { t: 50, r: 20, b: 10, l: 20 }, height: 300 },
    };
  }

  function errorAgainst(report, costKey, title, axisTitle) {
    const t = report.point_table;
    const traces = [];
    report.measures.forEach((m) => {
      const color = MEASURE_COLORS[m.key];
      const front = report.pareto[m.key][costKey];
      const label = (p) => 'point ' + t.index[p] + ': R/dx ' + fmt(t.R_over_dx[p]) + ', R/dl ' + fmt(t.R_over_dl[p]);
      traces.push({ type: 'scatter', mode: 'markers', name: m.label, x: t[costKey], y: t[m.key],
                    text: t.index.map((_, p) => label(p)), marker: { color: color, size: 5, opacity: 0.45 },
                    visible: m.key === 'wall' ? true : 'legendonly' });
      traces.push({ type: 'scatter', mode: 'lines+markers', name: 'Pareto front, ' + m.key,
                    x: pick(t[costKey], front), y: pick(t[m.key], front), text: front.map(label),
                    line: { color: color, shape: 'hv' }, marker: { color: color, size: 8 },
                    visible: m.key === 'wall' ? true : 'legendonly' });
    });
    return { traces: traces, layout: layout(title, axis(axisTitle, LOG), axis('error', LOG)) };
  }

  function costModel(report) {
    const c = report.cost_model;
    if (!c.model) return null;
    const t = report.point_table, m = c.model;
    const runs = (i) => (m.seconds_per_run === null || !t.runs ? 0 : m.seconds_per_run * t.runs[i]);
    const predicted = t.particles.map((p, i) =>
      m.seconds_per_particle * p + runs(i) + m.seconds_per_face * t.faces[i] + m.seconds_constant);
    const traces = [{ type: 'scatter', mode: 'markers', name: 'all points (model fitted on all)',
                      x: t.seconds, y: predicted, marker: { size: 5, opacity: 0.5 } }];
    const v = c.validation;
    if (v && v.measured) {
      traces.push({ type: 'scatter', mode: 'markers', name: 'held out (model fitted without them)',
                    x: v.measured, y: v.predicted, marker: { size: 8, symbol: 'diamond', color: '#d62728' } });
    }
    const finite = t.seconds.filter((x) => x > 0);
    const lo = Math.min(...finite), hi = Math.max(...finite);
    traces.push({ type: 'scatter', mode: 'lines', name: 'predicted = measured', x: [lo, hi], y: [lo, hi],
                  line: { color: 'black', dash: 'dot' } });
    return { traces: traces,
             layout: layout('Cost model — predicted against measured time of one evaluation',
                            axis('measured (s)', LOG), axis('predicted (s)', LOG)) };
  }

  const FIGURES = [
    ['fig2', fig2], ['fig3', fig3], ['fig4', fig4], ['table1', table1],
    ['error_vs_time', (r) => errorAgainst(r, 'seconds', 'Error against run time, with the Pareto front',
                                          'measured time of one evaluation (s)')],
    ['error_vs_interactions', (r) => errorAgainst(r, 'interactions', 'Error against interaction count, with the Pareto front',
                                                  'particles + faces in the support')],
    ['cost_model', costModel],
  ];

  // --- the summary beside the figures ---------------------------------------------------------
  function summary(report) {
    const box = el('section', { class: 'summary' });
    const c = report.cost_model;
    const lines = [];
    lines.push(report.source + ': ' + report.points.with_results + ' of ' + report.points.total +
               ' points, engine ' + report.engine_version);
    if (c.model) {
      const m = c.model;
      lines.push('Cost model: t = ' + fmt(m.seconds_per_particle * 1e9) + ' ns × particles + ' +
                 (m.seconds_per_run === null ? '' : fmt(m.seconds_per_run * 1e9) + ' ns × runs + ') +
                 fmt(m.seconds_per_face * 1e9) + ' ns × faces + ' + fmt(m.seconds_constant * 1e9) + ' ns');
      if (c.validation && c.validation.max_relative_error !== undefined) {
        lines.push('Held out: ' + c.validation.held_out_points + ' points, max relative error ' +
                   fmt(100 * c.validation.max_relative_error, 2) + ' %, median ' +
                   fmt(100 * c.validation.median_relative_error, 2) + ' %');
      } else if (c.validation && c.validation.error) {
        lines.push('Cost model not checked: ' + c.validation.error);
      }
    } else {
      lines.push('Cost model: ' + c.error);
    }
    const f3 = report.figures.fig3;
    lines.push('Observed orders ' + report.wall_probe.name + ': E_dx ' + fmt(f3.E_dx.order) + ', E_dl ' + fmt(f3.E_dl.order));
    lines.push('Timing: ' + report.method.timing);
    lines.forEach((text) => box.appendChild(el('p', {}, text)));
    if (report.cheapest) box.appendChild(cheapestTable(report.cheapest));
    box.appendChild(matchesTable(report.table1_matches));
    return box;
  }

  function table(headers, rows, caption) {
    const t = el('table');
    if (caption) t.appendChild(el('caption', {}, caption));
    const head = el('tr');
    headers.forEach((h) => head.appendChild(el('th', {}, h)));
    t.appendChild(head);
    rows.forEach((cells) => {
      const tr = el('tr');
      cells.forEach((c) => tr.appendChild(el('td', {}, c)));
      t.appendChild(tr);
    });
    return t;
  }

  function cheapestTable(cheapest) {
    const rows = [];
    // The answer's measure first, then the others for comparison.
    const entries = Object.entries(cheapest.by_measure)
      .sort(([a], [b]) => (b === cheapest.measure) - (a === cheapest.measure));
    entries.forEach(([measure, e]) => {
      const name = measure === cheapest.measure ? measure + ' (the answer)' : measure;
      if (!e.met) { rows.push([name, e.message, '', '']); return; }
      const d = (p) => 'R/dx ' + fmt(p.R_over_dx) + ', R/dl ' + fmt(p.R_over_dl) + ' (error ' + fmt(p[measure]) + ')';
      rows.push([name, d(e.seconds) + ', ' + us(e.seconds.seconds), d(e.interactions) + ', ' +
                 fmt(e.interactions.interactions, 4) + ' interactions']);
    });
    return table(['error measure', 'cheapest by time', 'cheapest by interactions'], rows,
                 'Cheapest discretization with error ≤ ' + cheapest.target + ', by ' + cheapest.measure +
                 ': ' + cheapest.measure_label);
  }

  function matchesTable(matches) {
    // Differences the timings cannot resolve are counted apart, never as negative times.
    const unresolved = (g) => g.wasted.filter((w) => w.below_resolution).length;
    const rows = matches.map((g) => [fmt(g.R_over_dx, 4), fmt(g.R_over_dl_match, 4), fmt(g.dl_over_dx_match, 3),
                                     g.at_match ? fmt(g.at_match.R_over_dl, 4) : (g.note || '—'),
                                     String(g.wasted.length),
                                     us(g.wasted_seconds) + (unresolved(g) ? ' (' + unresolved(g) + ' below the timing resolution)' : '')]);
    return table(['R/dx', 'R/dl* (Table I match)', 'dl/dx', 'reached at R/dl', 'finer R/dl (wasted)',
                  'their extra time, summed'], rows, 'Faces beyond the Table I match buy no accuracy');
  }

  // --- drawing --------------------------------------------------------------------------------
  function writeStatus(status) {
    let node = document.getElementById('figure-status');
    if (!node) {
      node = el('pre', { id: 'figure-status', hidden: '' });
      document.body.appendChild(node);
    }
    status.errors = errors.slice();
    node.textContent = JSON.stringify(status);
  }

  function pointsOf(trace) {
    if (trace.type === 'heatmap') return trace.z.reduce((n, row) => n + row.filter((v) => v !== null).length, 0);
    if (trace.type === 'table') return trace.cells.values[0].length;
    return (trace.x || []).filter((v) => v !== null && v !== undefined).length;
  }

  /// Draws `report` into `container` (emptied first). Resolves with the status.
  async function drawReport(report, container, extra) {
    const status = Object.assign({ state: 'drawing', figures: {}, expected: {} }, extra || {});
    container.textContent = '';
    try {
      container.appendChild(summary(report));
      for (const [id, build] of FIGURES) {
        const figure = build(report);
        if (!figure) continue;
        status.expected[id] = figure.traces.length;
        const div = el('div', { id: 'figure-' + id, class: 'figure' });
        container.appendChild(div);
        await global.Plotly.newPlot(div, figure.traces, figure.layout, { responsive: true });
        status.figures[id] = { traces: div.data.length, points: div.data.map(pointsOf) };
      }
      status.state = 'drawn';
    } catch (e) {
      errors.push('drawing failed: ' + (e && e.stack ? e.stack : String(e)));
      status.state = 'error';
    }
    writeStatus(status);
    return status;
  }

  global.SphbimFigures = { drawReport: drawReport, writeStatus: writeStatus, errors: errors };
})(window);
