/* sitetwin UI: the token, live updates over Server-Sent Events, tabs, the Gantt's
 * dependencies and now line, speech input. Plain JavaScript, no build step, no eval.
 *
 * The server renders every view; this script only decides *when* to fetch one again:
 * each panel names the event types that make it stale (data-live), and a visible panel
 * is re-fetched (htmx "refresh" trigger, one request in flight per panel, the last one
 * queued) while a hidden one is re-fetched when it is shown.
 */
(function () {
  "use strict";

  var KEY = "sitetwin.token";
  var store = {
    get: function () {
      return sessionStorage.getItem(KEY) || localStorage.getItem(KEY) || "";
    },
    set: function (token, remember) {
      sessionStorage.setItem(KEY, token);
      if (remember) localStorage.setItem(KEY, token);
      else localStorage.removeItem(KEY);
    },
    clear: function () {
      sessionStorage.removeItem(KEY);
      localStorage.removeItem(KEY);
    },
  };

  var state = { source: null, revision: 0, retry: null, ganttTimer: null };
  window.sitetwin = state;

  function $(sel, root) {
    return (root || document).querySelector(sel);
  }
  function $$(sel, root) {
    return Array.prototype.slice.call((root || document).querySelectorAll(sel));
  }

  function flash(text) {
    var box = $("#flash");
    if (!box) return;
    box.textContent = text;
    box.dataset.shown = text ? "1" : "";
    clearTimeout(box._timer);
    if (text) box._timer = setTimeout(function () { flash(""); }, 8000);
  }

  function errorText(xhr) {
    try {
      var body = JSON.parse(xhr.responseText);
      if (body && body.error) return body.error;
    } catch (e) { /* not JSON */ }
    return "The service answered " + xhr.status + ".";
  }

  function signOut(why) {
    store.clear();
    if (state.source) state.source.close();
    var q = why ? "?why=" + encodeURIComponent(why) : "";
    location.assign("/ui/" + q);
  }

  // -- every htmx request carries the token -------------------------------------------------

  document.addEventListener("htmx:configRequest", function (e) {
    var token = store.get();
    if (token) e.detail.headers["Authorization"] = "Bearer " + token;
  });

  document.addEventListener("htmx:responseError", function (e) {
    var xhr = e.detail.xhr;
    if (xhr.status === 401) {
      signOut("Your token is no longer valid: sign in again.");
      return;
    }
    var target = e.detail.target;
    if (target && target.id === "app") {
      target.textContent = errorText(xhr);
      return;
    }
    flash(errorText(xhr));
  });

  document.addEventListener("htmx:sendError", function () {
    flash("The service cannot be reached right now.");
  });

  // Keep focus where it was when a panel is replaced (bars, selects, buttons with an id).
  var focusedId = null;
  document.addEventListener("htmx:beforeSwap", function (e) {
    var active = document.activeElement;
    focusedId = active && active.id && e.detail.target.contains(active) ? active.id : null;
  });

  document.addEventListener("htmx:afterSettle", function (e) {
    if (e.detail.target.id === "app") startDashboard();
  });

  document.addEventListener("htmx:afterSwap", function (e) {
    var target = e.detail.target;
    if (target.id === "app") return;
    if (target.dataset && target.dataset.live !== undefined) delete target.dataset.stale;
    if (focusedId) {
      var again = document.getElementById(focusedId);
      if (again) again.focus({ preventScroll: true });
      focusedId = null;
    }
    if (target.id === "gantt-body") initGantt(target);
    if (target.id === "command-result") {
      var first = $("#command-confirm:not([disabled])", target) || $("#command-cancel", target);
      if (first) first.focus();
      if ($("#command-applied", target)) $("#command-text").value = "";
    }
  });

  // -- sign-in page -------------------------------------------------------------------------

  function safeNext(next) {
    return next && next.indexOf("/ui/sites/") === 0 && next.indexOf("//") === -1 ? next : null;
  }

  function listSites(sites) {
    var nav = $("#site-list");
    nav.textContent = "";
    if (!sites.length) {
      nav.textContent = "This token may not see any open site.";
      return;
    }
    var ul = document.createElement("ul");
    sites.forEach(function (s) {
      var li = document.createElement("li");
      var a = document.createElement("a");
      a.href = s.url;
      a.textContent = s.name + " (" + s.id + ")";
      li.appendChild(a);
      ul.appendChild(li);
    });
    nav.appendChild(ul);
    var link = $("a", nav);
    if (link) link.focus();
  }

  function checkToken(token) {
    return fetch("/ui/signin", {
      method: "POST",
      headers: { "Content-Type": "application/json" },
      body: JSON.stringify({ token: token }),
    }).then(function (res) { return res.json(); });
  }

  function initSignIn() {
    var form = $("#signin-form");
    var msg = $("#signin-message");
    var params = new URLSearchParams(location.search);
    var next = safeNext(params.get("next"));
    if (params.get("why")) msg.textContent = params.get("why");
    else if (store.get()) {
      // Signed in already (this tab, or remembered on this device): offer the sites.
      checkToken(store.get()).then(function (body) {
        if (!body.ok) {
          store.clear();
          return;
        }
        msg.textContent = body.message + ".";
        listSites(body.sites);
      }).catch(function () { /* the form still works */ });
    }
    form.addEventListener("submit", function (ev) {
      ev.preventDefault();
      var token = form.elements.token.value.trim();
      msg.textContent = "Checking…";
      checkToken(token)
        .then(function (body) {
          msg.textContent = body.message;
          if (!body.ok) {
            form.elements.token.select();
            return;
          }
          store.set(token, form.elements.remember.checked);
          if (next) location.assign(next);
          else if (body.sites.length === 1) location.assign(body.sites[0].url);
          else listSites(body.sites);
        })
        .catch(function () { msg.textContent = "The service cannot be reached."; });
    });
    form.elements.token.focus();
  }

  // -- site page ----------------------------------------------------------------------------

  function initSite() {
    if (!store.get()) {
      var next = location.pathname + location.hash;
      location.replace("/ui/?next=" + encodeURIComponent(next));
      return;
    }
    htmx.ajax("GET", document.body.dataset.ui + "/dashboard", { target: "#app", swap: "innerHTML" });
  }

  function visible(el) {
    return !el.closest("[hidden]");
  }

  function refresh(panel) {
    delete panel.dataset.stale;
    htmx.trigger(panel, "refresh");
  }

  function showTab(key, focus) {
    var tabs = $$('[role="tab"]');
    if (!tabs.some(function (t) { return t.dataset.tab === key; })) key = tabs[0].dataset.tab;
    tabs.forEach(function (t) {
      var on = t.dataset.tab === key;
      t.setAttribute("aria-selected", on ? "true" : "false");
      t.tabIndex = on ? 0 : -1;
      if (on && focus) t.focus();
    });
    $$(".view").forEach(function (v) {
      v.hidden = v.dataset.view !== key;
      if (!v.hidden) {
        $$("[data-live]", v).forEach(function (p) {
          if (p.dataset.stale || p.dataset.refreshOnShow) refresh(p);
        });
      }
    });
    if (location.hash !== "#" + key) history.replaceState(null, "", "#" + key);
  }

  function initTabs() {
    var list = $('[role="tablist"]');
    list.addEventListener("click", function (e) {
      var tab = e.target.closest('[role="tab"]');
      if (tab) showTab(tab.dataset.tab, false);
    });
    list.addEventListener("keydown", function (e) {
      var tabs = $$('[role="tab"]', list);
      var i = tabs.indexOf(document.activeElement);
      if (i < 0) return;
      var j = { ArrowRight: i + 1, ArrowLeft: i - 1, Home: 0, End: tabs.length - 1 }[e.key];
      if (j === undefined) return;
      e.preventDefault();
      j = (j + tabs.length) % tabs.length;
      showTab(tabs[j].dataset.tab, true);
    });
    showTab(location.hash.slice(1) || "tasks", false);
  }

  function setConn(kind, text) {
    var box = $("#conn");
    if (!box) return;
    var sym = { live: "●", connecting: "○", reconnecting: "◌", closed: "✕" }[kind] || "○";
    box.dataset.state = kind;
    box.textContent = "";
    var s = document.createElement("span");
    s.className = "sym";
    s.setAttribute("aria-hidden", "true");
    s.textContent = sym;
    box.appendChild(s);
    box.appendChild(document.createTextNode(" " + text));
  }

  function onEvent(e) {
    var rev = Number(e.lastEventId) || 0;
    if (rev > state.revision) state.revision = rev;
    $$("[data-live]").forEach(function (p) {
      var live = p.dataset.live;
      if (!live) return;
      if (live !== "*" && live.split(" ").indexOf(e.type) < 0) return;
      if (visible(p)) refresh(p);
      else p.dataset.stale = "1";
    });
  }

  function connect() {
    var body = document.body;
    var types = (body.dataset.eventTypes || "").split(" ").filter(Boolean);
    var url =
      body.dataset.api + "/stream?since=" + state.revision +
      "&access_token=" + encodeURIComponent(store.get());
    var es = new EventSource(url);
    state.source = es;
    setConn("connecting", "connecting…");
    es.onopen = function () { setConn("live", "live"); };
    es.onerror = function () {
      if (es.readyState === EventSource.CLOSED) {
        setConn("closed", "disconnected, retrying…");
        clearTimeout(state.retry);
        state.retry = setTimeout(connect, 5000);
      } else {
        setConn("reconnecting", "reconnecting…");
      }
    };
    types.forEach(function (t) { es.addEventListener(t, onEvent); });
  }

  function startDashboard() {
    var dash = $("#dashboard");
    if (!dash) return;
    state.revision = Number(dash.dataset.revision) || 0;
    initTabs();
    $("#signout").addEventListener("click", function () { signOut(""); });
    dash.addEventListener("click", function (e) {
      var count = e.target.closest("[data-filter-status]");
      if (count) {
        var select = $("#tasks-status");
        select.value = count.dataset.filterStatus;
        select.dispatchEvent(new Event("change", { bubbles: true }));
        return;
      }
      var jump = e.target.closest("[data-show-tab]");
      if (jump) showTab(jump.dataset.showTab, true);
      var close = e.target.closest("[data-dismiss]");
      if (close && close.closest("#command-result")) {
        $("#command-result").textContent = "";
        if (!jump) $("#command-text").focus();
      }
    });
    initSpeech();
    connect();
    if (!state.ganttTimer) state.ganttTimer = setInterval(tickGantt, 1000);
    performance.mark("sitetwin:dashboard");
  }

  // -- Gantt --------------------------------------------------------------------------------

  function bbox(g) {
    var r = g.querySelector("rect");
    var x = Number(r.getAttribute("x"));
    var y = Number(r.getAttribute("y"));
    return { x: x, y: y, w: Number(r.getAttribute("width")), h: Number(r.getAttribute("height")) };
  }

  function initGantt(root) {
    var svg = $("svg.gantt-svg", root);
    if (!svg) return;
    svg._t0 = performance.now();
    var bars = $$("g.bar.plan", svg);
    var byTask = {};
    var succ = {};
    bars.forEach(function (g) {
      var t = g.dataset.task;
      (byTask[t] = byTask[t] || []).push(g);
      (g.dataset.after || "").split(" ").filter(Boolean).forEach(function (p) {
        (succ[p] = succ[p] || []).indexOf(t) < 0 && succ[p].push(t);
      });
    });
    var order = bars.slice().sort(function (a, b) { return bbox(a).x - bbox(b).x || bbox(a).y - bbox(b).y; });
    var deps = $("#gantt-deps", svg);
    var detail = $("#gantt-detail", root);
    var current = -1;

    function clear() {
      $$(".focus, .pred, .succ", svg).forEach(function (g) { g.classList.remove("focus", "pred", "succ"); });
      deps.textContent = "";
    }

    function arrow(from, to) {
      var a = bbox(from);
      var b = bbox(to);
      var x1 = a.x + a.w, y1 = a.y + a.h / 2, x2 = b.x, y2 = b.y + b.h / 2;
      var mid = Math.max(x1 + 6, (x1 + x2) / 2);
      var p = document.createElementNS("http://www.w3.org/2000/svg", "path");
      p.setAttribute("d", "M" + x1 + "," + y1 + " C" + mid + "," + y1 + " " + mid + "," + y2 + " " + x2 + "," + y2);
      p.setAttribute("class", "dep");
      p.setAttribute("marker-end", "url(#gantt-arrow)");
      deps.appendChild(p);
    }

    function show(g) {
      clear();
      var t = g.dataset.task;
      var preds = (g.dataset.after || "").split(" ").filter(Boolean);
      var next = succ[t] || [];
      (byTask[t] || []).forEach(function (b) { b.classList.add("focus"); });
      preds.forEach(function (p) {
        (byTask[p] || []).forEach(function (b) { b.classList.add("pred"); });
        if (byTask[p]) arrow(byTask[p][0], g);
      });
      next.forEach(function (s) {
        (byTask[s] || []).forEach(function (b) { b.classList.add("succ"); });
        if (byTask[s]) arrow(g, byTask[s][0]);
      });
      var title = $("title", g);
      var words = title ? title.textContent.split("\n").join(" · ") : t;
      if (next.length) words += " · needed by " + next.join(", ");
      if (!preds.length && !next.length) words += " · no dependencies";
      detail.textContent = words;
    }

    svg.addEventListener("mouseover", function (e) {
      var g = e.target.closest("g.bar.plan");
      if (g) show(g);
    });
    svg.addEventListener("mouseleave", function () {
      if (document.activeElement !== svg) clear();
    });
    svg.addEventListener("keydown", function (e) {
      var step = { ArrowRight: 1, ArrowDown: 1, ArrowLeft: -1, ArrowUp: -1 }[e.key];
      if (!step || !order.length) return;
      e.preventDefault();
      current = (current + step + order.length) % order.length;
      show(order[current]);
    });
    svg.addEventListener("blur", clear);
  }

  function tickGantt() {
    $$("svg.gantt-svg[data-speed]").forEach(function (svg) {
      if (svg.dataset.live !== "1" || !svg._t0) return;
      var speed = Number(svg.dataset.speed);
      var now = Number(svg.dataset.now) + ((performance.now() - svg._t0) / 3600000) * speed;
      var x = Number(svg.dataset.left) + now * Number(svg.dataset.scale);
      var width = svg.viewBox.baseVal.width;
      if (x > width - 2) x = width - 2;
      var line = $("#gantt-now line", svg);
      var label = $("#gantt-now text", svg);
      if (!line) return;
      line.setAttribute("x1", x);
      line.setAttribute("x2", x);
      label.setAttribute("x", x + 3);
      var minutes = Math.round(now * 60);
      label.textContent = "now " + Math.floor(minutes / 60) + ":" + String(minutes % 60).padStart(2, "0");
      $$("g.bar.actual.running rect", svg).forEach(function (r) {
        var w = x - Number(r.getAttribute("x"));
        if (w > 0) r.setAttribute("width", w.toFixed(1));
      });
    });
  }

  // -- speech input -------------------------------------------------------------------------

  function initSpeech() {
    var button = $("#speak");
    if (!button) return;
    var input = $("#command-text");
    var Recognition = window.SpeechRecognition || window.webkitSpeechRecognition;
    var server = button.dataset.speech === "server" && navigator.mediaDevices && window.MediaRecorder;
    if (!server && !Recognition) {
      button.hidden = true;
      return;
    }
    var busy = null;

    function pressed(on) {
      button.setAttribute("aria-pressed", on ? "true" : "false");
      button.lastChild.textContent = on ? " Stop" : " Speak";
      button.classList.toggle("recording", on);
    }

    function browserSpeech() {
      if (busy) {
        busy.stop();
        return;
      }
      var rec = new Recognition();
      rec.lang = navigator.language || "en-US";
      rec.interimResults = true;
      rec.onresult = function (e) {
        var text = "";
        for (var i = 0; i < e.results.length; i++) text += e.results[i][0].transcript;
        input.value = text;
      };
      rec.onerror = function (e) { flash("Speech recognition: " + e.error); };
      rec.onend = function () {
        busy = null;
        pressed(false);
        input.focus();
      };
      busy = rec;
      pressed(true);
      rec.start();
    }

    function serverSpeech() {
      if (busy) {
        busy.stop();
        return;
      }
      navigator.mediaDevices.getUserMedia({ audio: true }).then(function (stream) {
        var chunks = [];
        var rec = new MediaRecorder(stream);
        rec.ondataavailable = function (e) { chunks.push(e.data); };
        rec.onstop = function () {
          stream.getTracks().forEach(function (t) { t.stop(); });
          busy = null;
          pressed(false);
          var blob = new Blob(chunks, { type: rec.mimeType || "audio/webm" });
          input.placeholder = "Transcribing…";
          fetch(document.body.dataset.ui + "/transcribe", {
            method: "POST",
            headers: {
              Authorization: "Bearer " + store.get(),
              "Content-Type": (blob.type || "audio/webm").split(";")[0],
            },
            body: blob,
          })
            .then(function (res) {
              return res.json().then(function (body) {
                if (!res.ok) throw new Error(body.error || res.status);
                return body;
              });
            })
            .then(function (body) {
              input.value = body.text;
              input.focus();
            })
            .catch(function (err) { flash("Transcription failed: " + err.message); });
        };
        busy = rec;
        pressed(true);
        rec.start();
        setTimeout(function () { if (busy === rec) rec.stop(); }, 30000);
      }).catch(function () { flash("The microphone is not available."); });
    }

    button.addEventListener("click", server ? serverSpeech : browserSpeech);
  }

  // -- start --------------------------------------------------------------------------------

  function start() {
    var page = document.body.dataset.page;
    if (page === "signin") initSignIn();
    else if (page === "site") initSite();
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
