// The page of sphbim-server: the sweeps with live progress (GET /v1/sweeps, polled), the
// report of the chosen one drawn by figures.js (GET /v1/sweeps/{id}/report, refreshed while
// the sweep runs), and the discretized scene of one of its points
// (GET /v1/sweeps/{id}/points/{index}/scene.svg: Fig. 2's point until another is chosen).
// ?sweep=ID chooses a sweep; #token=TOKEN is sent as a Bearer token.
//
// After drawing the scene, #scene-status holds JSON for tests: {"state": "drawn", "sweep",
// "point", "probe", "realization", "particles", "face_points", "faces"} (counts of the SVG's
// elements), or {"state": "refused", "status", "detail"}.
(function () {
  'use strict';

  const POLL_MS = 2000;
  const REPORT_REFRESH_MS = 10000;
  const params = new URLSearchParams(location.search);
  const token = new URLSearchParams(location.hash.slice(1)).get('token');
  let chosen = params.has('sweep') ? Number(params.get('sweep')) : null;
  let chosenState = null;
  let reportDrawnAt = 0;
  let drawing = false;

  function headers() {
    return token ? { Authorization: 'Bearer ' + token } : {};
  }

  async function getJson(url) {
    const response = await fetch(url, { headers: headers(), cache: 'no-store' });
    const body = await response.json();
    if (!response.ok) throw new Error(url + ': ' + response.status + ' ' + (body.detail || body.title || ''));
    return body;
  }

  function cell(text) {
    const td = document.createElement('td');
    td.textContent = text;
    return td;
  }

  function progressCell(sweep) {
    const td = document.createElement('td');
    const bar = document.createElement('progress');
    bar.max = 1;
    bar.value = sweep.progress;
    td.appendChild(bar);
    td.appendChild(document.createTextNode(' ' + Math.round(100 * sweep.progress) + ' %'));
    return td;
  }

  function renderSweeps(items) {
    const body = document.getElementById('sweep-rows');
    body.textContent = '';
    items.forEach((s) => {
      const tr = document.createElement('tr');
      tr.className = s.id === chosen ? 'chosen' : '';
      tr.appendChild(cell(String(s.id)));
      tr.appendChild(cell(s.state));
      tr.appendChild(progressCell(s));
      tr.appendChild(cell(s.counts.done + ' / ' + s.total + (s.counts.failed ? ' (' + s.counts.failed + ' failed)' : '')));
      tr.appendChild(cell(s.eta_seconds === null ? '—' : s.eta_seconds.toFixed(1) + ' s'));
      tr.appendChild(cell(s.axis_keys.join(', ')));
      tr.addEventListener('click', () => choose(s.id));
      body.appendChild(tr);
    });
    document.getElementById('sweeps-empty').hidden = items.length > 0;
  }

  // --- the discretized scene of the selected point ------------------------------------------
  const scene = { sweep: null, url: null };

  function sceneInput(id) {
    return document.getElementById('scene-' + id);
  }

  function writeSceneStatus(status) {
    document.getElementById('scene-status').textContent = JSON.stringify(status);
  }

  /// Fetches the picture with the token (an <img> could not send it) and shows it from a blob.
  async function drawScene() {
    const point = sceneInput('point').value.trim() || '0';
    const probe = sceneInput('probe').value.trim() || '0';
    const realization = sceneInput('realization').value.trim() || '0';
    const url = '/v1/sweeps/' + chosen + '/points/' + encodeURIComponent(point) + '/scene.svg?probe=' +
                encodeURIComponent(probe) + '&realization=' + encodeURIComponent(realization);
    const error = document.getElementById('scene-error');
    document.getElementById('scene').hidden = false;
    try {
      const response = await fetch(url, { headers: headers(), cache: 'no-store' });
      const text = await response.text();
      if (!response.ok) {
        // A point, probe or realization the sweep does not have: said on the page, not an error of it.
        let detail = text;
        try { detail = JSON.parse(text).detail; } catch (e) { /* not a problem document */ }
        error.textContent = 'Point ' + point + ', probe ' + probe + ': ' + detail;
        error.hidden = false;
        writeSceneStatus({ state: 'refused', status: response.status, detail: detail });
        return;
      }
      const svg = new DOMParser().parseFromString(text, 'image/svg+xml');
      const count = (selector) => svg.querySelectorAll(selector + ':not(.legend)').length;
      if (scene.url) URL.revokeObjectURL(scene.url);
      scene.url = URL.createObjectURL(new Blob([text], { type: 'image/svg+xml' }));
      document.getElementById('scene-picture').src = scene.url;
      error.hidden = true;
      writeSceneStatus({ state: 'drawn', sweep: chosen, point: Number(point), probe: Number(probe),
                         realization: Number(realization), particles: count('circle.particle'),
                         face_points: count('circle.face-point'), faces: count('line.face') });
    } catch (e) {
      console.error('scene of point ' + point + ' failed: ' + e.message);
    }
  }

  /// A click on a point of the error plots selects it (their labels read "point N: ...").
  function selectOnClick(report) {
    ['error_vs_time', 'error_vs_interactions'].forEach((id) => {
      const div = document.getElementById('figure-' + id);
      if (!div || !div.on) return;
      div.on('plotly_click', (event) => {
        const match = /^point (\d+):/.exec(String((event.points[0] || {}).text || ''));
        if (!match) return;
        sceneInput('point').value = match[1];
        drawScene();
      });
    });
    // A new sweep starts at its Fig. 2 point (the one nearest Fig. 1's discretization).
    if (scene.sweep !== chosen) {
      scene.sweep = chosen;
      sceneInput('point').value = report.figures.fig2 ? String(report.figures.fig2.index) : '0';
      sceneInput('probe').value = '0';
      sceneInput('realization').value = '0';
      drawScene();
    }
  }

  function choose(id) {
    chosen = id;
    reportDrawnAt = 0;
    history.replaceState(null, '', '?sweep=' + id + location.hash);
    refresh();
  }

  async function drawChosen() {
    if (chosen === null || drawing) return;
    drawing = true;
    try {
      const target = document.getElementById('target').value.trim();
      const query = target ? '?target=' + encodeURIComponent(target) : '';
      const report = await getJson('/v1/sweeps/' + chosen + '/report' + query);
      document.getElementById('report-title').textContent = 'Sweep ' + chosen + ' (' + chosenState + ')';
      await SphbimFigures.drawReport(report, document.getElementById('report'),
                                     { sweep: chosen, sweep_state: chosenState });
      reportDrawnAt = Date.now();
      selectOnClick(report);
    } catch (e) {
      console.error('report of sweep ' + chosen + ' failed: ' + e.message);
      SphbimFigures.writeStatus({ state: 'error', sweep: chosen, figures: {}, expected: {} });
    } finally {
      drawing = false;
    }
  }

  async function refresh() {
    try {
      const page = await getJson('/v1/sweeps?limit=50');
      if (chosen === null && page.items.length > 0) chosen = page.items[0].id;
      const current = page.items.find((s) => s.id === chosen);
      const previousState = chosenState;
      chosenState = current ? current.state : chosenState;
      renderSweeps(page.items);
      // The report is drawn once, again when the sweep's state changes, and every
      // REPORT_REFRESH_MS while it runs.
      const running = chosenState === 'running' || chosenState === 'pending';
      if (reportDrawnAt === 0 || previousState !== chosenState ||
          (running && Date.now() - reportDrawnAt > REPORT_REFRESH_MS)) {
        await drawChosen();
      }
    } catch (e) {
      console.error('sweep list failed: ' + e.message);
    }
  }

  document.getElementById('scene-form').addEventListener('submit', (e) => {
    e.preventDefault();
    if (chosen !== null) drawScene();
  });
  document.getElementById('target-form').addEventListener('submit', (e) => {
    e.preventDefault();
    reportDrawnAt = 0;
    drawChosen();
  });
  refresh();
  setInterval(refresh, POLL_MS);
})();
