// voxbench explore: shows the frames the server renders and sends the pointer, wheel, key and
// touch events back. The state of the view lives on the server; window.vb exposes what the
// page got (tests read it).
'use strict';
(function () {
  const token = new URLSearchParams(location.search).get('token') || '';
  const canvas = document.getElementById('canvas');
  const ctx2d = canvas.getContext('2d');
  const message = document.getElementById('message');
  const statusText = document.getElementById('status');
  const timeline = document.getElementById('timeline');
  const playButton = document.getElementById('play');
  const planners = document.getElementById('planners');
  const vb = { header: null, frames: 0, sharpFrames: 0, widgets: [], scenes: [], errors: [], closed: null, seq: 0 };
  window.vb = vb;

  let seq = 0;
  let ws = null;
  const send = (msg) => {
    if (!ws || ws.readyState !== WebSocket.OPEN) return;
    msg.seq = ++seq;
    vb.seq = seq;
    ws.send(JSON.stringify(msg));
  };
  vb.send = send;

  const showMessage = (text) => { message.textContent = text; message.style.display = text ? 'block' : 'none'; };

  // ---- size: the canvas in CSS pixels is the frame size ----
  let sentW = 0, sentH = 0;
  const sendSize = () => {
    const r = canvas.getBoundingClientRect();
    const w = Math.max(16, Math.min(4096, Math.round(r.width)));
    const h = Math.max(16, Math.min(4096, Math.round(r.height)));
    if (w === sentW && h === sentH) return;
    sentW = w; sentH = h;
    canvas.width = w; canvas.height = h;
    send({ t: 'size', w, h });
  };
  let resizeTimer = 0;
  window.addEventListener('resize', () => { clearTimeout(resizeTimer); resizeTimer = setTimeout(sendSize, 120); });

  // ---- pointer: mouse and touch (one finger drags, two fingers pinch = wheel) ----
  const pos = (e) => { const r = canvas.getBoundingClientRect(); return { x: e.clientX - r.left, y: e.clientY - r.top }; };
  let pendingMove = null;
  const flushMove = () => { if (pendingMove) { send(pendingMove); pendingMove = null; } };
  const touches = new Map();
  let pinch = 0;
  canvas.addEventListener('pointerdown', (e) => {
    canvas.focus();
    canvas.setPointerCapture(e.pointerId);
    if (e.pointerType === 'touch') {
      touches.set(e.pointerId, pos(e));
      if (touches.size === 2) {
        const [a, b] = [...touches.values()];
        pinch = Math.hypot(a.x - b.x, a.y - b.y);
        send({ t: 'up', ...a, b: 0 });
        return;
      }
      if (touches.size > 2) return;
    }
    const p = pos(e);
    send({ t: 'down', x: p.x, y: p.y, b: e.button, shift: e.shiftKey, ctrl: e.ctrlKey, alt: e.altKey });
    e.preventDefault();
  });
  canvas.addEventListener('pointermove', (e) => {
    const p = pos(e);
    if (e.pointerType === 'touch' && touches.has(e.pointerId)) {
      touches.set(e.pointerId, p);
      if (touches.size === 2) {
        const [a, b] = [...touches.values()];
        const d = Math.hypot(a.x - b.x, a.y - b.y);
        if (pinch > 0 && Math.abs(d - pinch) > 2) {
          send({ t: 'wheel', x: (a.x + b.x) / 2, y: (a.y + b.y) / 2, dy: (pinch - d) * 2 });
          pinch = d;
        }
        return;
      }
    }
    // Moves are sent at most once per animation frame.
    const first = pendingMove === null;
    pendingMove = { t: 'move', x: p.x, y: p.y };
    if (first) requestAnimationFrame(flushMove);
  });
  const up = (e) => {
    if (e.pointerType === 'touch') {
      const wasPinch = touches.size >= 2;
      touches.delete(e.pointerId);
      if (wasPinch) { pinch = 0; return; }
    }
    flushMove();
    const p = pos(e);
    send({ t: 'up', x: p.x, y: p.y, b: e.button < 0 ? 0 : e.button, shift: e.shiftKey });
  };
  canvas.addEventListener('pointerup', up);
  // Leaving the canvas moves ImGui's mouse away, so no panel stays highlighted.
  canvas.addEventListener('pointerleave', (e) => { if (e.buttons === 0) send({ t: 'move', x: -10000, y: -10000 }); });
  canvas.addEventListener('pointercancel', up);
  canvas.addEventListener('wheel', (e) => {
    const p = pos(e);
    const dy = e.deltaMode === 1 ? e.deltaY * 40 : e.deltaY;
    send({ t: 'wheel', x: p.x, y: p.y, dy: Math.max(-10000, Math.min(10000, dy)) });
    e.preventDefault();
  }, { passive: false });
  canvas.addEventListener('dblclick', (e) => { const p = pos(e); send({ t: 'dbl', x: p.x, y: p.y }); });
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  const key = (down) => (e) => {
    if (e.key.length > 32) return;
    send({ t: 'key', key: e.key, down, shift: e.shiftKey, ctrl: e.ctrlKey, alt: e.altKey });
    if (down && e.key.length === 1 && !e.ctrlKey && !e.altKey) send({ t: 'text', text: e.key });
    if (e.key === ' ' || e.key.startsWith('Arrow') || e.key === 'Tab') e.preventDefault();
  };
  canvas.addEventListener('keydown', key(true));
  canvas.addEventListener('keyup', key(false));

  // ---- the bar: replay timeline, play / pause, planners, save ----
  timeline.addEventListener('input', () => send({ t: 'set', path: 'Replay/Time', value: Number(timeline.value) }));
  let playing = false;
  playButton.addEventListener('click', () => send({ t: 'play', on: !playing }));
  document.getElementById('save').addEventListener('click', () => send({ t: 'save' }));

  const buildPlanners = (widgets) => {
    planners.textContent = '';
    for (const w of widgets) {
      if (!w.path.startsWith('Trial/Planners/')) continue;
      const name = w.path.slice('Trial/Planners/'.length);
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = w.value;
      box.dataset.path = w.path;
      box.addEventListener('change', () => send({ t: 'set', path: w.path, value: box.checked }));
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = w.color || '#888';
      label.append(box, swatch, document.createTextNode(name));
      planners.append(label);
    }
  };

  const syncBar = (h) => {
    const t = h.values['Replay/Time'];
    if (document.activeElement !== timeline && typeof t === 'number') timeline.value = t;
    playing = h.playing;
    playButton.innerHTML = playing ? '&#10074;&#10074; pause' : '&#9654; play';
    for (const box of planners.querySelectorAll('input')) {
      const v = h.values[box.dataset.path];
      if (typeof v === 'boolean') box.checked = v;
    }
  };

  // ---- frames: [u32 header length][header JSON][JPEG]; the newest one is drawn ----
  let drawing = false, queued = null, fpsFrames = 0, fpsSince = performance.now(), fps = 0;
  const draw = async (header, jpeg) => {
    if (drawing) { queued = [header, jpeg]; return; }
    drawing = true;
    try {
      // The pixels as rendered: no colour-space conversion of the untagged image.
      const blob = new Blob([jpeg], { type: header.format === 'png' ? 'image/png' : 'image/jpeg' });
      const bitmap = await createImageBitmap(blob, { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
      if (canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
        canvas.width = bitmap.width; canvas.height = bitmap.height;
      }
      ctx2d.drawImage(bitmap, 0, 0);
      bitmap.close();
      vb.header = header;
      vb.frames++;
      if (header.kind === 'sharp') vb.sharpFrames++;
      fpsFrames++;
      const now = performance.now();
      if (now - fpsSince > 1000) { fps = fpsFrames * 1000 / (now - fpsSince); fpsFrames = 0; fpsSince = now; }
      statusText.textContent = `${header.w}x${header.h} ${header.kind} | render ${header.renderMs.toFixed(0)} ms | ` +
        `${fps.toFixed(0)} fps | seq ${header.seq}` + (header.selected !== 'none' ? ` | ${header.selected}` : '');
      syncBar(header);
    } finally {
      drawing = false;
      if (queued) { const [h, j] = queued; queued = null; draw(h, j); }
    }
  };

  const onMessage = (ev) => {
    if (typeof ev.data === 'string') {
      const m = JSON.parse(ev.data);
      if (m.t === 'widgets') { vb.widgets = m.widgets; vb.gl = m.gl; buildPlanners(m.widgets); document.title = `voxbench explore: ${m.title}`; }
      if (m.t === 'error') { vb.errors.push(m.message); showMessage(m.message); if (!m.fatal) setTimeout(() => showMessage(''), 4000); }
      if (m.t === 'scene') {
        vb.scenes.push(m);
        const a = document.createElement('a');
        a.href = URL.createObjectURL(new Blob([m.text], { type: 'application/yaml' }));
        a.download = m.name;
        document.body.append(a);
        a.click();
        a.remove();
        statusText.textContent = m.path ? `saved ${m.path}` : `saved ${m.name}`;
      }
      return;
    }
    const data = ev.data;
    const n = new DataView(data).getUint32(0, true);
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 4, n)));
    draw(header, new Uint8Array(data, 4 + n));
  };

  const connect = () => {
    const url = `ws://${location.host}/ws?token=${encodeURIComponent(token)}`;
    ws = new WebSocket(url);
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => { statusText.textContent = 'connected'; sentW = sentH = 0; sendSize(); };
    ws.onmessage = onMessage;
    ws.onclose = (e) => {
      vb.closed = { code: e.code, reason: e.reason };
      showMessage(`disconnected${e.reason ? ': ' + e.reason : ''} (reload to reconnect)`);
    };
  };
  connect();
})();
