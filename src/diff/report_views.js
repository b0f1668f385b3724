// The report's views for each pair: side by side, slider, blink, onion skin, diff, and
// pixel-exact zoom. Self-contained (no network): it reuses the images already embedded
// in the section. The URL fragment picks a view for every pair, e.g.
// report.html#view=slider&pos=30 or #view=zoom&zoom=8, so a view can be linked (and
// screenshotted headless).
(function () {
  var VIEWS = ['side by side', 'slider', 'blink', 'onion', 'diff', 'zoom'];
  var hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    var p = kv.split('=');
    if (p[0]) hash[p[0]] = decodeURIComponent(p[1] || '');
  });
  var loaded = 0, total = 0;
  function count() {
    document.body.setAttribute('data-images-loaded', loaded + '/' + total);
  }
  document.querySelectorAll('section.pair').forEach(function (sec) {
    var imgs = sec.querySelectorAll('.row img');
    var byLabel = {};
    imgs.forEach(function (im) {
      byLabel[im.alt] = im;
      total++;
      var done = function () { if (im.naturalWidth > 0) { loaded++; count(); } };
      if (im.complete) done(); else im.addEventListener('load', done);
    });
    var e = imgs[0], a = imgs[1], d = byLabel.diff;
    if (!e || !a) return;
    var box = document.createElement('div');
    box.className = 'views';
    var tabs = document.createElement('div');
    tabs.className = 'tabs';
    var stage = document.createElement('div');
    stage.className = 'stage';
    var under = document.createElement('img'), over = document.createElement('img');
    under.className = 'under'; over.className = 'over';
    stage.appendChild(under); stage.appendChild(over);
    var zoomrow = document.createElement('div');
    zoomrow.className = 'zoomrow';
    var pos = document.createElement('input');
    pos.type = 'range'; pos.min = 0; pos.max = 100; pos.className = 'pos';
    pos.value = hash.pos || 50;
    var zoom = document.createElement('input');
    zoom.type = 'range'; zoom.min = 1; zoom.max = 16; zoom.className = 'zoom';
    zoom.value = hash.zoom || 4;
    var label = document.createElement('span');
    label.className = 'hint';
    var timer = null, view = 'side by side';
    function apply() {
      var p = +pos.value, z = +zoom.value;
      clearInterval(timer); timer = null;
      sec.querySelector('.row').style.display = view === 'side by side' ? '' : 'none';
      stage.style.display = ['slider', 'blink', 'onion', 'diff'].indexOf(view) >= 0 ? '' : 'none';
      zoomrow.style.display = view === 'zoom' ? '' : 'none';
      pos.style.display = view === 'slider' || view === 'onion' ? '' : 'none';
      zoom.style.display = view === 'zoom' ? '' : 'none';
      under.src = view === 'diff' && d ? d.src : a.src;
      over.src = e.src;
      over.style.clipPath = 'none'; over.style.opacity = 1; over.style.visibility = 'visible';
      label.textContent = '';
      if (view === 'slider') {
        over.style.clipPath = 'inset(0 ' + (100 - p) + '% 0 0)';
        label.textContent = 'left of ' + p + ' %: expected; right: actual';
      } else if (view === 'onion') {
        over.style.opacity = p / 100;
        label.textContent = 'expected at ' + p + ' % over actual';
      } else if (view === 'blink') {
        var on = true;
        timer = setInterval(function () {
          on = !on; over.style.visibility = on ? 'visible' : 'hidden';
          label.textContent = on ? 'expected' : 'actual';
        }, 600);
        label.textContent = 'expected (click to toggle)';
      } else if (view === 'diff') {
        over.style.visibility = 'hidden';
        label.textContent = d ? 'diff' : 'no diff image';
      } else if (view === 'zoom') {
        zoomrow.innerHTML = '';
        imgs.forEach(function (im) {
          var c = document.createElement('figure');
          var z2 = im.cloneNode();
          z2.style.width = im.naturalWidth * z + 'px';
          c.appendChild(z2);
          var cap = document.createElement('figcaption');
          cap.textContent = im.alt + ' ×' + z;
          c.appendChild(cap);
          zoomrow.appendChild(c);
        });
      }
      tabs.querySelectorAll('button').forEach(function (b) {
        b.className = b.textContent === view ? 'on' : '';
      });
    }
    VIEWS.forEach(function (v) {
      var b = document.createElement('button');
      b.type = 'button'; b.textContent = v;
      b.addEventListener('click', function () { view = v; apply(); });
      tabs.appendChild(b);
    });
    stage.addEventListener('click', function () {
      if (view === 'blink') over.style.visibility = over.style.visibility === 'hidden' ? 'visible' : 'hidden';
    });
    pos.addEventListener('input', apply);
    zoom.addEventListener('input', apply);
    box.appendChild(tabs); box.appendChild(stage); box.appendChild(zoomrow);
    box.appendChild(pos); box.appendChild(zoom); box.appendChild(label);
    sec.appendChild(box);
    if (VIEWS.indexOf(hash.view) >= 0) view = hash.view;
    apply();
  });
  count();
})();
