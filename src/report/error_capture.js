// Collects the page's errors before anything else runs, for the self-test.
(function () {
  'use strict';
  window.__errors = [];
  window.addEventListener('error', function (e) { window.__errors.push(String(e.message || e)); });
  var ce = console.error;
  console.error = function () { window.__errors.push(Array.prototype.join.call(arguments, ' ')); ce.apply(console, arguments); };
})();
