// The flipbook page's player. FRAMES (frame number, time, image URL, golden URL), FPS and
// GOLDEN are written before this script. Self-contained (no network). The URL fragment sets
// the start: page.html#frame=12&view=slider&pos=30&play=1, so a state can be linked (and
// screenshotted headless); `scrub=` and `keys=` replay a drag of the scrub bar and key presses.
(function () {
  var VIEWS = ['side by side', 'slider', 'onion', 'difference'];
  var hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var p = kv.split('=');
    if (p[0]) hash[p[0]] = decodeURIComponent(p[1] || '');
  });
  var N = FRAMES.length, k = 0, timer = null, view = 'side by side';
  var player = document.getElementById('player');
  function el(tag, cls, parent) {
    var e = document.createElement(tag);
    if (cls) e.className = cls;
    if (parent) parent.appendChild(e);
    return e;
  }
  var controls = el('div', 'controls tabs', player);
  var play = el('button', '', controls); play.type = 'button';
  var back = el('button', '', controls); back.type = 'button'; back.textContent = '◀';
  var fwd = el('button', '', controls); fwd.type = 'button'; fwd.textContent = '▶';
  var scrub = el('input', 'scrub', controls);
  scrub.type = 'range'; scrub.min = 0; scrub.max = N - 1; scrub.value = 0;
  var fpsLabel = el('label', '', controls); fpsLabel.textContent = 'fps ';
  var fps = el('input', '', fpsLabel);
  fps.type = 'number'; fps.min = 0.1; fps.max = 240; fps.step = 'any'; fps.value = hash.fps || FPS;
  fps.style.width = '5em';
  var loopLabel = el('label', '', controls);
  var loop = el('input', '', loopLabel); loop.type = 'checkbox'; loop.checked = hash.loop !== '0';
  loopLabel.appendChild(document.createTextNode(' loop'));
  var counter = el('span', '', controls); counter.id = 'counter';

  var tabs = null, pos = null, hint = null;
  var row = el('div', 'row', player);
  var f1 = el('figure', '', row), i1 = el('img', '', f1), c1 = el('figcaption', '', f1);
  i1.alt = 'frame'; c1.textContent = 'frame';
  var i2 = null;
  var stage = el('div', 'stage', player);
  var under = el('img', 'under', stage), over = el('img', 'over', stage);
  under.alt = 'frame'; over.alt = 'golden';
  if (GOLDEN) {
    var f2 = el('figure', '', row), c2;
    i2 = el('img', '', f2); c2 = el('figcaption', '', f2);
    i2.alt = 'golden'; c2.textContent = 'golden';
    tabs = el('div', 'tabs', player);
    player.insertBefore(tabs, row);
    VIEWS.forEach(function (v) {
      var b = el('button', '', tabs); b.type = 'button'; b.textContent = v;
      b.addEventListener('click', function () { view = v; show(); });
    });
    pos = el('input', 'pos', player);
    pos.type = 'range'; pos.min = 0; pos.max = 100; pos.value = hash.pos || 50;
    pos.addEventListener('input', show);
    hint = el('span', 'hint', player);
    if (VIEWS.indexOf(hash.view) >= 0) view = hash.view;
  }

  var plot = document.getElementById('plot'), cursor = document.getElementById('cursor');
  var x0 = plot ? +plot.getAttribute('data-x0') : 0, dx = plot ? +plot.getAttribute('data-dx') : 0;
  var plotImg = plot ? plot.querySelector('img') : null, cursorAt = 0;
  // The cursor in pixels of the plot image as displayed (the box around it may be wider).
  function placeCursor() {
    if (cursor && plotImg) {
      cursor.style.left = (plotImg.offsetLeft + cursorAt * plotImg.clientWidth) + 'px';
    }
  }
  if (plotImg) {
    plotImg.addEventListener('load', placeCursor);
    window.addEventListener('resize', placeCursor);
  }

  var loaded = {};
  function mark(im) {
    var done = function () {
      if (im.naturalWidth > 0) loaded[im.src] = true;
      document.body.setAttribute('data-images-loaded', String(Object.keys(loaded).length));
    };
    if (im.complete) done(); else im.addEventListener('load', done, { once: true });
  }

  function show() {
    var f = FRAMES[k], g = f.golden;
    var split = view !== 'side by side';
    row.style.display = split ? 'none' : '';
    stage.style.display = split ? '' : 'none';
    i1.src = f.src; mark(i1);
    if (i2) {
      if (g) { i2.src = g; i2.style.visibility = 'visible'; mark(i2); } else i2.style.visibility = 'hidden';
    }
    under.src = f.src;
    if (g) over.src = g;
    over.style.display = g && split ? '' : 'none';
    over.style.clipPath = 'none'; over.style.opacity = 1; over.className = 'over';
    if (hint) hint.textContent = g ? '' : 'no golden for this frame';
    if (g && pos) {
      var p = +pos.value;
      pos.style.display = view === 'slider' || view === 'onion' ? '' : 'none';
      if (view === 'slider') {
        over.style.clipPath = 'inset(0 ' + (100 - p) + '% 0 0)';
        hint.textContent = 'left of ' + p + ' %: golden; right: frame';
      } else if (view === 'onion') {
        over.style.opacity = p / 100;
        hint.textContent = 'golden at ' + p + ' % over the frame';
      } else if (view === 'difference') {
        over.className = 'over blend';
        hint.textContent = '|frame − golden| per channel: black where they agree';
      }
    }
    if (tabs) tabs.querySelectorAll('button').forEach(function (b) {
      b.className = b.textContent === view ? 'on' : '';
    });
    scrub.value = k;
    counter.textContent = 'frame ' + f.frame + ' (' + (k + 1) + ' of ' + N + ') · t = ' +
      f.time.toFixed(3) + ' s';
    document.body.setAttribute('data-frame', String(f.frame));
    if (cursor) {
      cursorAt = x0 + dx * f.time;
      placeCursor();
      document.body.setAttribute('data-cursor', (100 * cursorAt).toFixed(2));
    }
  }
  function stop() { clearTimeout(timer); timer = null; play.textContent = 'play'; }
  function tick() {
    if (k + 1 < N) k++;
    else if (loop.checked) k = 0;
    else { stop(); return; }
    show();
    timer = setTimeout(tick, 1000 / Math.max(0.1, +fps.value || FPS));
  }
  function start() {
    if (k + 1 >= N && !loop.checked) k = 0;
    play.textContent = 'pause';
    timer = setTimeout(tick, 1000 / Math.max(0.1, +fps.value || FPS));
  }
  function step(d) { stop(); k = Math.min(N - 1, Math.max(0, k + d)); show(); }
  play.addEventListener('click', function () { if (timer) stop(); else start(); });
  back.addEventListener('click', function () { step(-1); });
  fwd.addEventListener('click', function () { step(1); });
  scrub.addEventListener('input', function () { stop(); k = +scrub.value; show(); });
  document.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'INPUT' && e.target.type === 'number') return;
    if (e.key === 'ArrowLeft') { step(-1); e.preventDefault(); }
    else if (e.key === 'ArrowRight') { step(1); e.preventDefault(); }
    else if (e.key === ' ') { if (timer) stop(); else start(); e.preventDefault(); }
  });
  if (hash.frame !== undefined) {
    for (var i = 0; i < N; i++) if (FRAMES[i].frame <= +hash.frame) k = i;
  }
  stop();
  show();
  // What a user does, replayed from the fragment through the same handlers: `scrub=I` drags
  // the scrub bar to the I-th frame, `keys=ArrowRight,ArrowLeft,…` presses those keys.
  if (hash.scrub !== undefined) {
    scrub.value = hash.scrub;
    scrub.dispatchEvent(new Event('input'));
  }
  if (hash.keys) hash.keys.split(',').forEach(function (key) {
    document.dispatchEvent(new KeyboardEvent('keydown', { key: key }));
  });
  if (hash.play === '1') start();
})();
