(function () {
  "use strict";
  // Clicking an action (in the grid or the list) or a decision highlights its plan line.
  function highlight(id) {
    var line = document.getElementById(id);
    if (!line) { return; }
    var old = document.querySelectorAll(".line.hl");
    for (var i = 0; i < old.length; i++) { old[i].classList.remove("hl"); }
    line.classList.add("hl");
    if (line.scrollIntoView) { line.scrollIntoView({block: "center"}); }
  }
  var targets = document.querySelectorAll("[data-target]");
  for (var i = 0; i < targets.length; i++) {
    targets[i].addEventListener("click", function (ev) {
      ev.preventDefault();
      highlight(this.getAttribute("data-target"));
    });
    targets[i].addEventListener("keydown", function (ev) {
      if (ev.key === "Enter") { highlight(this.getAttribute("data-target")); }
    });
  }
}());
