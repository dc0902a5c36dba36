// The memory table: every node kind, searchable by kind, name, tag or id; rows update live from
// `memory` messages, and a node created after the page loaded joins the table when it matches
// the search (the same test the server's search makes), newest first.
export default {
  id: 'memory',
  title: 'Memory',
  order: 40,
  mount(el, dash) {
    const input = dash.el('input', { type: 'text', id: 'memory-search', placeholder: 'search: kind, name, tag, id' });
    const count = dash.el('span', { class: 'muted' });
    const tbody = dash.el('tbody');
    el.append(dash.el('div', { class: 'row' }, input, count),
      dash.el('table', { id: 'memory-table' },
        dash.el('thead', {}, dash.el('tr', {}, ...['id', 'kind', 'name', 'position', 'tags'].map((h) => dash.el('th', {}, h)))), tbody));
    const rows = new Map();  // id -> <tr>
    const processed = new Set();  // ids of the rows applied since the last search (tests wait on it)
    const fmt = (p) => (p ? p.map((v) => v.toFixed(1)).join(', ') : '');
    // What a row shows: a row whose shown text is the same is left alone (not its update time).
    const shownOf = (r) => JSON.stringify([r.kind, r.name, fmt(r.position), r.tags]);
    const render = (r) => dash.el('tr', { 'data-id': r.id, 'data-shown': shownOf(r) },
      dash.el('td', {}, r.id), dash.el('td', {}, r.kind), dash.el('td', {}, r.name),
      dash.el('td', {}, fmt(r.position)), dash.el('td', {}, ...(r.tags || []).map((t) => dash.el('span', { class: 'tag' }, t))));
    const LIMIT = 300;
    // The server's search rule: the words of kind, name, ref_type, id and tags contain the query.
    const matches = (r, q) => !q || [r.kind, r.name, r.ref_type, String(r.id), ...(r.tags || [])]
      .join(' ').toLowerCase().includes(q);
    let total = 0;
    const showCount = () => { count.textContent = `${rows.size} of ${total}`; };
    let seq = 0;
    async function search() {
      const mine = ++seq;
      const res = await dash.api('GET', '/api/memory?limit=' + LIMIT + '&q=' + encodeURIComponent(input.value.trim()));
      if (mine !== seq) return;  // a newer search is on its way
      rows.clear();
      processed.clear();
      tbody.replaceChildren(...res.rows.map((r) => { const tr = render(r); rows.set(r.id, tr); return tr; }));
      total = res.total;
      showCount();
    }
    let timer = null;
    input.addEventListener('input', () => { clearTimeout(timer); timer = setTimeout(search, 150); });
    dash.on('hello', () => search());
    // Changed rows wait here and are applied a few times a second, not per message.
    const pending = new Map();
    const apply = dash.painter(() => {
      const q = input.value.trim().toLowerCase();
      for (const [id, r] of pending) {
        const old = rows.get(id);
        if (old && old.dataset.shown === shownOf(r)) continue;
        const tr = render(r);
        tr.className = 'flash';
        if (old) old.replaceWith(tr);
        else if (matches(r, q)) {  // new since the search: on top, the table bounded as the search is
          // With the whole match on screen this node is a new one; else it may be one the search cut off.
          if (rows.size === total) ++total;
          tbody.prepend(tr);
          if (rows.size >= LIMIT) { const lastRow = tbody.lastElementChild; rows.delete(Number(lastRow.dataset.id)); lastRow.remove(); }
        } else continue;
        rows.set(id, tr);
      }
      for (const id of pending.keys()) processed.add(id);
      pending.clear();
      showCount();
    });
    dash.on('memory', (m) => {
      for (const r of m.nodes || []) pending.set(r.id, r);
      for (const id of m.removed || []) {
        if (rows.has(id)) { rows.get(id).remove(); rows.delete(id); --total; showCount(); }
        pending.delete(id);
      }
      if (pending.size) apply();
    });
    return { search, rows: () => [...rows.keys()], processed: (id) => processed.has(id) };
  },
};
