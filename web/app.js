// The page of sphbim-server: the sweeps with live progress (GET /v1/sweeps, polled), and the
// report of the chosen one drawn by figures.js (GET /v1/sweeps/{id}/report, refreshed while
// the sweep runs). ?sweep=ID chooses a sweep; #token=TOKEN is sent as a Bearer token.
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

  document.getElementById('target-form').addEventListener('submit', (e) => {
    e.preventDefault();
    reportDrawnAt = 0;
    drawChosen();
  });
  refresh();
  setInterval(refresh, POLL_MS);
})();
