// The report's loader (a classic script): three.js, OrbitControls and the
// page's module are inlined as text; they are imported from blob: URLs,
// since a page opened from disk can import no other file. Errors are shown
// on the page and kept in window.tvErrors (the browser test reads them).
(function () {
  'use strict';
  var status = document.getElementById('tv-status');
  window.tvErrors = [];
  function fail(message) {
    window.tvErrors.push(String(message));
    status.dataset.state = 'error';
    status.textContent = 'The report could not be drawn: ' + message;
  }
  window.tvFail = fail;
  window.addEventListener('error', function (e) { fail(e.message || e); });
  window.addEventListener('unhandledrejection', function (e) { fail((e.reason && e.reason.message) || e.reason); });
  var consoleError = console.error;
  console.error = function () {
    window.tvErrors.push(Array.prototype.join.call(arguments, ' '));
    consoleError.apply(console, arguments);
  };
  function moduleUrl(text) { return URL.createObjectURL(new Blob([text], { type: 'text/javascript' })); }
  function source(id) { return document.getElementById(id).textContent; }
  var three = moduleUrl(source('tv-three'));
  var orbit = moduleUrl(source('tv-orbit').replace(/from\s*['"]three['"]/g, "from '" + three + "'"));
  var app = moduleUrl(source('tv-app').replace("'tv:three'", "'" + three + "'").replace("'tv:orbit'", "'" + orbit + "'"));
  import(app).catch(function (e) { fail((e && e.message) || e); });
})();
