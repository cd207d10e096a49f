// The style and scripts of index.html's replays and sortable tables (see replay_script.h).
#include "replay_script.h"

namespace kickscope::reports::detail {

const char* const kReplayStyle = R"css(
.replay { margin: 1em 0 2em; max-width: 1000px; outline: none; }
.replay h3 { margin: .2em 0 .4em; }
.rp-field { display: block; width: 100%; height: auto; border: 1px solid #ddd; background: #327d2e; }
.rp-controls { display: flex; flex-wrap: wrap; gap: .4em; align-items: center; margin: .5em 0; }
.rp-controls button { font: inherit; padding: .15em .6em; cursor: pointer; }
.rp-controls button[data-action=play] { min-width: 5em; font-weight: bold; }
.rp-time { font-variant-numeric: tabular-nums; min-width: 9em; }
.rp-timeline { font-size: 12px; user-select: none; margin: .3em 0; }
.rp-row { display: flex; align-items: stretch; height: 16px; margin: 3px 0; }
.rp-label { flex: none; width: 7.5em; padding-right: .6em; text-align: right; color: #555; line-height: 16px; }
.rp-track { position: relative; flex: 1; background: #f2f2f2; cursor: pointer; }
.rp-row:first-child { height: 22px; }
.rp-scrub { background: #dfeedd; }
.rp-scrub:focus { outline: 2px solid #146edc; }
.rp-gap { position: absolute; top: 0; bottom: 0; pointer-events: none;
  background: repeating-linear-gradient(45deg, #b5b5b5 0 3px, #ececec 3px 7px); }
.rp-tick { position: absolute; top: 0; bottom: 0; border-left: 1px solid #9a9a9a; padding-left: 2px; font-size: 10px;
  line-height: 12px; color: #222; pointer-events: none; white-space: nowrap; z-index: 1;
  text-shadow: 0 0 2px #ffffff, 0 0 2px #ffffff; }
.rp-cursor { position: absolute; top: -2px; bottom: -2px; left: 0; width: 2px; margin-left: -1px; background: #d03030;
  pointer-events: none; z-index: 3; }
.rp-ev { position: absolute; top: 2px; bottom: 2px; min-width: 3px; margin: 0; padding: 0; border: 0;
  border-radius: 2px; background: #999; cursor: pointer; }
.rp-ev:hover, .rp-ev:focus { outline: 2px solid #282828; z-index: 2; }
.rp-ev.rp-blue { background: #146edc; }
.rp-ev.rp-yellow { background: #ffd700; box-shadow: inset 0 0 0 1px #282828; }
.rp-ev.rp-phase { top: 0; bottom: 0; border-radius: 0; min-width: 1px; box-shadow: none; }
.rp-ev.rp-kick { width: 3px; margin-left: -1px; }
.rp-ev.rp-pass { min-width: 4px; opacity: .85; }
.rp-ev.rp-pass.rp-o-intercepted, .rp-ev.rp-pass.rp-o-unreceived { opacity: .45; }
.rp-ev.rp-shot, .rp-ev.rp-goal, .rp-ev.rp-attack, .rp-ev.rp-offside { top: 1px; bottom: auto; width: 12px;
  height: 12px; margin-left: -6px; border-radius: 50%; }
.rp-ev.rp-shot { box-shadow: 0 0 0 2px #888888; }
.rp-ev.rp-shot.rp-blue { box-shadow: 0 0 0 2px #146edc; }
.rp-ev.rp-shot.rp-yellow { box-shadow: 0 0 0 2px #ffd700, 0 0 0 3px #282828; }
.rp-ev.rp-shot.rp-o-goal { background: #e62832; }
.rp-ev.rp-shot.rp-o-saved { background: #ff8c00; }
.rp-ev.rp-shot.rp-o-blocked { background: #aaaaaa; }
.rp-ev.rp-shot.rp-o-missed { background: #ffffff; }
.rp-ev.rp-shot.rp-o-wide { background: #a050c8; }
.rp-swatch { display: inline-block; width: 1.6em; height: .8em; margin: 0 .3em 0 .8em; vertical-align: middle; }
.rp-ev.rp-goal { width: 14px; height: 14px; top: 0; margin-left: -7px; box-shadow: 0 0 0 2px #e62832; }
.rp-ev.rp-goal.rp-revoked { box-shadow: 0 0 0 2px #aaaaaa; opacity: .6; }
.rp-ev.rp-attack { border-radius: 0; clip-path: polygon(50% 0, 100% 100%, 0 100%); }
.rp-ev.rp-offside { width: 4px; margin-left: -2px; border-radius: 0; }
.rp-ev.rp-offside.rp-offside-yes { background: #e62832; box-shadow: none; }
.rp-legend { font-size: 12px; color: #555; margin: .4em 0; }
.rp-shots table { margin-top: .4em; }
tr.rp-seek { cursor: pointer; }
tr.rp-seek:hover { background: #eef3ff; }
table.sortable th { cursor: pointer; }
table.sortable th[data-dir=asc]::after { content: " \25b2"; }
table.sortable th[data-dir=desc]::after { content: " \25bc"; }
details { margin: .6em 0; }
details > summary { cursor: pointer; font-weight: bold; }
)css";

const char* const kReplayScript = R"js(
(function () {
  'use strict';
  var replays = {};
  var order = [];
  var active = null;
  var kSpeeds = [0.25, 0.5, 1, 2, 4, 8];

  function clock(t) {
    var tenths = Math.round(Math.max(0, t) * 10);
    var s = Math.floor(tenths / 10) % 60;
    return Math.floor(tenths / 600) + ':' + (s < 10 ? '0' : '') + s + '.' + (tenths % 10);
  }

  function Replay(root) {
    var d = JSON.parse(root.querySelector('script.rp-data').textContent);
    this.root = root;
    this.d = d;
    this.match = d.match;
    this.duration = d.duration_s;
    this.t = 0;
    this.playing = false;
    this.speed = 1;
    this.raf = 0;
    this.timer = 0;
    this.playFrom = 0;
    this.playWall = 0;
    this.linkStored = 0;
    this.canvas = root.querySelector('canvas.rp-field');
    this.ctx = this.canvas.getContext('2d');
    var n = d.frames_ms.length;
    this.ft = new Float64Array(n);
    for (var i = 0; i < n; i++) this.ft[i] = d.frames_ms[i] / 1000;
    this.objects = d.tracks.map(function (tr) {
      var xy = new Float64Array(2 * n).fill(NaN);
      tr.runs.forEach(function (run) {
        for (var k = 1, f = run[0]; k + 1 < run.length; k += 2, f++) {
          xy[2 * f] = run[k] / 1000;
          xy[2 * f + 1] = run[k + 1] / 1000;
        }
      });
      return { object: tr.object, id: tr.id, xy: xy };
    });
    this.ball = this.objects.filter(function (o) { return o.object === 'ball'; })[0] || null;
    this.robots = this.objects.filter(function (o) { return o.object !== 'ball'; });
    var f = d.field;
    this.wallX = f.length_m / 2 + f.boundary_goal_line_m;
    this.wallY = f.width_m / 2 + f.boundary_width_m;
    this.scale = this.canvas.width / (2 * this.wallX);
    this.fieldImage = this.drawField();
    this.playButton = root.querySelector('[data-action=play]');
    this.speedSelect = root.querySelector('select[data-action=speed]');
    this.timeText = root.querySelector('.rp-time');
    this.link = root.querySelector('.rp-link');
    this.scrub = root.querySelector('.rp-scrub');
    this.cursors = root.querySelectorAll('.rp-cursor');
    this.bindControls();
    this.render();
  }

  Replay.prototype.toPx = function (x, y) {
    return [(x + this.wallX) * this.scale, (this.wallY - y) * this.scale];
  };

  Replay.prototype.drawField = function () {
    var f = this.d.field, c = this.d.colors, s = this.scale;
    var off = document.createElement('canvas');
    off.width = this.canvas.width;
    off.height = this.canvas.height;
    var g = off.getContext('2d');
    var self = this;
    function px(x, y) { return self.toPx(x, y); }
    function rect(x0, y0, x1, y1) {
      var a = px(x0, y1), b = px(x1, y0);
      g.strokeRect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
    }
    g.fillStyle = c.grass;
    g.fillRect(0, 0, off.width, off.height);
    g.strokeStyle = c.line;
    g.lineWidth = Math.max(2, f.line_width_m * s);
    var hl = f.length_m / 2, hw = f.width_m / 2;
    rect(-hl, -hw, hl, hw);
    g.beginPath();
    var top = px(0, hw), bottom = px(0, -hw), centre = px(0, 0);
    g.moveTo(top[0], top[1]);
    g.lineTo(bottom[0], bottom[1]);
    g.stroke();
    g.beginPath();
    g.arc(centre[0], centre[1], f.center_circle_radius_m * s, 0, 2 * Math.PI);
    g.stroke();
    g.beginPath();
    g.arc(centre[0], centre[1], g.lineWidth + 1, 0, 2 * Math.PI);
    g.fillStyle = c.line;
    g.fill();
    [-1, 1].forEach(function (side) {
      var dw = f.defense_width_m / 2, gw = f.goal_width_m / 2;
      rect(side > 0 ? hl - f.defense_depth_m : -hl, -dw, side > 0 ? hl : -hl + f.defense_depth_m, dw);
      var mouth = side * hl, back = side * (hl + f.goal_depth_m);
      var a = px(Math.min(mouth, back), gw), b = px(Math.max(mouth, back), -gw);
      g.fillStyle = c.goal_net;
      g.fillRect(a[0], a[1], b[0] - a[0], b[1] - a[1]);
      var p = [px(mouth, gw), px(back, gw), px(back, -gw), px(mouth, -gw)];
      g.save();
      g.lineWidth += 2;
      g.beginPath();
      g.moveTo(p[0][0], p[0][1]);
      for (var k = 1; k < 4; k++) g.lineTo(p[k][0], p[k][1]);
      g.stroke();
      g.restore();
    });
    return off;
  };

  // The frame index i with ft[i] <= t (-1 before the first frame).
  Replay.prototype.frameAt = function (t) {
    var lo = 0, hi = this.ft.length - 1, r = -1;
    while (lo <= hi) {
      var mid = (lo + hi) >> 1;
      if (this.ft[mid] <= t + 1e-6) { r = mid; lo = mid + 1; } else { hi = mid - 1; }
    }
    return r;
  };

  // Where the frames around t put the objects: interpolated between two frames at most gap_s apart, a frame
  // itself for up to one frame spacing before the first frame or after the last one before a gap, nothing in a
  // gap.
  Replay.prototype.sampleAt = function (t) {
    var n = this.ft.length, i = this.frameAt(t);
    if (n === 0) return { gap: true, i: -1, j: -1, a: 0 };
    if (i < 0) {
      if (this.ft[0] - t <= this.d.frame_spacing_s + 1e-6) return { gap: false, i: 0, j: -1, a: 0 };
      return { gap: true, i: -1, j: -1, a: 0 };
    }
    var j = i + 1 < n ? i + 1 : -1;
    if (j >= 0 && this.ft[j] - this.ft[i] <= this.d.gap_s) {
      return { gap: false, i: i, j: j, a: (t - this.ft[i]) / (this.ft[j] - this.ft[i]) };
    }
    if (t - this.ft[i] <= this.d.frame_spacing_s + 1e-6) return { gap: false, i: i, j: -1, a: 0 };
    return { gap: true, i: i, j: -1, a: 0 };
  };

  // An object's position [x, y] (m) at a sampleAt() result, or null; [x, y, vx, vy] when it moves between frames.
  Replay.prototype.position = function (o, s) {
    if (s.gap) return null;
    var xi = o.xy[2 * s.i], yi = o.xy[2 * s.i + 1];
    if (s.j < 0) return isNaN(xi) ? null : [xi, yi];
    var xj = o.xy[2 * s.j], yj = o.xy[2 * s.j + 1];
    if (!isNaN(xi) && !isNaN(xj)) {
      var dt = this.ft[s.j] - this.ft[s.i];
      return [xi + (xj - xi) * s.a, yi + (yj - yi) * s.a, (xj - xi) / dt, (yj - yi) / dt];
    }
    if (!isNaN(xi) && s.a < 0.5) return [xi, yi];
    if (!isNaN(xj) && s.a >= 0.5) return [xj, yj];
    return null;
  };

  Replay.prototype.within = function (list, t, fallback) {
    return list.filter(function (e) {
      var end = e.end !== undefined ? e.end : e.t + fallback;
      return t >= e.t - 1e-6 && t <= end;
    });
  };

  Replay.prototype.phaseAt = function (t) {
    var p = this.d.phases.filter(function (e) { return t >= e.t && t < e.end; });
    return p.length ? p[p.length - 1] : null;
  };

  Replay.prototype.state = function () {
    var s = this.sampleAt(this.t), self = this;
    var ball = this.ball ? this.position(this.ball, s) : null;
    var robots = [];
    this.robots.forEach(function (o) {
      var p = self.position(o, s);
      if (p) robots.push({ team: o.object, id: o.id, x_m: p[0], y_m: p[1] });
    });
    var phase = this.phaseAt(this.t);
    var activeEvents = [];
    var t = this.t;
    [['pass', this.d.passes, 0], ['offside', this.d.offside, 0], ['shot', this.d.shots, 2], ['goal', this.d.goals, 3],
     ['kick', this.d.kicks, 0.5], ['attack', this.d.attack_starts, 1.5]].forEach(function (k) {
      if (self.within(k[1], t, k[2]).length) activeEvents.push(k[0]);
    });
    return {
      match: this.match, t: this.t, duration_s: this.duration, playing: this.playing, speed: this.speed,
      frame: s.i, gap: s.gap, ball: ball ? { x_m: ball[0], y_m: ball[1] } : null, robots: robots,
      phase: phase ? phase.command : null, active: activeEvents
    };
  };

  Replay.prototype.arrow = function (g, a, b, color, dashed) {
    var dx = b[0] - a[0], dy = b[1] - a[1], len = Math.sqrt(dx * dx + dy * dy);
    if (len < 1) return;
    var ux = dx / len, uy = dy / len, h = Math.min(14, len / 2);
    g.save();
    g.strokeStyle = color;
    g.fillStyle = color;
    g.lineWidth = 3;
    if (dashed) g.setLineDash([8, 6]);
    g.beginPath();
    g.moveTo(a[0], a[1]);
    g.lineTo(b[0] - ux * h, b[1] - uy * h);
    g.stroke();
    g.setLineDash([]);
    g.beginPath();
    g.moveTo(b[0], b[1]);
    g.lineTo(b[0] - ux * h - uy * h * 0.5, b[1] - uy * h + ux * h * 0.5);
    g.lineTo(b[0] - ux * h + uy * h * 0.5, b[1] - uy * h - ux * h * 0.5);
    g.closePath();
    g.fill();
    g.restore();
  };

  Replay.prototype.label = function (g, text, p, color) {
    g.save();
    g.font = 'bold 13px sans-serif';
    g.lineWidth = 3;
    g.strokeStyle = 'rgba(0,0,0,0.75)';
    g.fillStyle = color;
    g.strokeText(text, p[0], p[1]);
    g.fillText(text, p[0], p[1]);
    g.restore();
  };

  Replay.prototype.drawEvents = function (g, t) {
    var self = this, c = this.d.colors, s = this.scale, f = this.d.field;
    function team(tm) { return tm === 'blue' ? c.blue : tm === 'yellow' ? c.yellow : c.muted; }
    this.within(this.d.offside, t, 0).forEach(function (o) {
      if (o.line_x === null) return;
      var a = self.toPx(o.line_x, f.width_m / 2), b = self.toPx(o.line_x, -f.width_m / 2);
      g.save();
      g.strokeStyle = o.offside ? c.goal : c.line;
      g.lineWidth = 2;
      g.setLineDash([10, 7]);
      g.beginPath();
      g.moveTo(a[0], a[1]);
      g.lineTo(b[0], b[1]);
      g.stroke();
      g.restore();
      var r = self.toPx(o.receiver_x, o.receiver_y);
      g.save();
      g.strokeStyle = o.offside ? c.goal : c.line;
      g.lineWidth = 2;
      g.beginPath();
      g.arc(r[0], r[1], 2.2 * f.robot_radius_m * s + 4, 0, 2 * Math.PI);
      g.stroke();
      g.restore();
      self.label(g, 'offside line' + (o.offside ? ': receiver offside' : ''), [a[0] + 5, a[1] + 16],
                 o.offside ? c.goal : c.line);
    });
    this.within(this.d.passes, t, 0).forEach(function (p) {
      var a = self.toPx(p.x, p.y);
      if (p.received) {
        self.arrow(g, a, self.toPx(p.to_x, p.to_y), team(p.team), false);
      } else {
        self.arrow(g, a, self.toPx(p.x + p.dir_x, p.y + p.dir_y), team(p.team), true);
      }
    });
    this.within(this.d.kicks, t, 0.5).forEach(function (k) {
      var a = self.toPx(k.x, k.y), age = (t - k.t) / 0.5;
      g.save();
      g.globalAlpha = 1 - age;
      g.strokeStyle = team(k.team);
      g.lineWidth = 3;
      g.beginPath();
      g.arc(a[0], a[1], 6 + 18 * age, 0, 2 * Math.PI);
      g.stroke();
      g.restore();
    });
    this.within(this.d.attack_starts, t, 1.5).forEach(function (e) {
      var a = self.toPx(e.x, e.y);
      g.save();
      g.fillStyle = team(e.team);
      g.strokeStyle = c.ink;
      g.lineWidth = 2;
      g.beginPath();
      g.moveTo(a[0], a[1] - 12);
      g.lineTo(a[0] + 10, a[1] + 8);
      g.lineTo(a[0] - 10, a[1] + 8);
      g.closePath();
      g.fill();
      g.stroke();
      g.restore();
      self.label(g, 'attack start (' + e.cause + ')', [a[0] + 14, a[1] + 4], team(e.team));
    });
    this.within(this.d.shots, t, 2).forEach(function (e) {
      var a = self.toPx(e.x, e.y);
      g.save();
      g.strokeStyle = team(e.team);
      g.lineWidth = 4;
      g.beginPath();
      g.arc(a[0], a[1], 16, 0, 2 * Math.PI);
      g.stroke();
      if (e.to_x !== undefined) {
        var b = self.toPx(e.to_x, e.to_y);
        g.strokeStyle = e.outcome === 'goal' ? c.goal : c.line;
        g.lineWidth = 2;
        g.setLineDash([4, 4]);
        g.beginPath();
        g.moveTo(a[0], a[1]);
        g.lineTo(b[0], b[1]);
        g.stroke();
      }
      g.restore();
      self.label(g, 'shot: ' + e.outcome, [a[0] + 20, a[1] - 12], e.outcome === 'goal' ? c.goal : c.line);
    });
  };

  Replay.prototype.drawTrail = function (g, t) {
    if (!this.ball) return;
    var i1 = this.frameAt(t), i0 = this.frameAt(t - 1), o = this.ball, self = this;
    if (i1 < 0) return;
    g.save();
    g.strokeStyle = this.d.colors.ball;
    g.globalAlpha = 0.6;
    g.lineWidth = 2;
    g.beginPath();
    var pen = false;
    for (var i = Math.max(i0, 0); i <= i1; i++) {
      var x = o.xy[2 * i], y = o.xy[2 * i + 1];
      var joined = pen && i > 0 && this.ft[i] - this.ft[i - 1] <= this.d.gap_s;
      if (isNaN(x)) { pen = false; continue; }
      var p = self.toPx(x, y);
      if (joined) g.lineTo(p[0], p[1]); else g.moveTo(p[0], p[1]);
      pen = true;
    }
    g.stroke();
    g.restore();
  };

  Replay.prototype.render = function () {
    var g = this.ctx, c = this.d.colors, f = this.d.field, s = this.scale, self = this, t = this.t;
    g.drawImage(this.fieldImage, 0, 0);
    var smp = this.sampleAt(t);
    this.drawEvents(g, t);
    if (!smp.gap) this.drawTrail(g, t);
    var r = Math.max(7, f.robot_radius_m * s);
    this.robots.forEach(function (o) {
      var p = self.position(o, smp);
      if (!p) return;
      var q = self.toPx(p[0], p[1]);
      g.beginPath();
      g.arc(q[0], q[1], r, 0, 2 * Math.PI);
      g.fillStyle = o.object === 'blue' ? c.blue : o.object === 'yellow' ? c.yellow : c.muted;
      g.fill();
      g.lineWidth = 1.5;
      g.strokeStyle = c.ink;
      g.stroke();
      if (p.length === 4 && Math.sqrt(p[2] * p[2] + p[3] * p[3]) > 0.15) {
        var v = Math.sqrt(p[2] * p[2] + p[3] * p[3]);
        g.beginPath();
        g.moveTo(q[0], q[1]);
        g.lineTo(q[0] + (p[2] / v) * (r + 6), q[1] - (p[3] / v) * (r + 6));
        g.lineWidth = 2.5;
        g.strokeStyle = c.ink;
        g.stroke();
      }
      g.fillStyle = o.object === 'yellow' ? c.ink : '#ffffff';
      g.font = 'bold ' + Math.round(r * 1.15) + 'px sans-serif';
      g.textAlign = 'center';
      g.textBaseline = 'middle';
      g.fillText(String(o.id), q[0], q[1] + 0.5);
      g.textAlign = 'start';
      g.textBaseline = 'alphabetic';
    });
    var ball = this.ball ? this.position(this.ball, smp) : null;
    if (ball) {
      var b = this.toPx(ball[0], ball[1]);
      g.beginPath();
      g.arc(b[0], b[1], Math.max(5, f.ball_radius_m * s), 0, 2 * Math.PI);
      g.fillStyle = c.ball;
      g.fill();
      g.lineWidth = 1.5;
      g.strokeStyle = c.ink;
      g.stroke();
    }
    var phase = this.phaseAt(t);
    this.label(g, clock(t) + (phase ? '  ' + phase.command : ''), [10, 20], '#ffffff');
    this.d.goals.forEach(function (e) {
      if (t < e.t || t > e.t + 3) return;
      g.save();
      g.font = 'bold 40px sans-serif';
      g.textAlign = 'center';
      var text = 'GOAL ' + (self.d.teams[e.team] || e.team) + (e.revoked ? ' (revoked)' : '');
      g.lineWidth = 6;
      g.strokeStyle = 'rgba(0,0,0,0.8)';
      g.strokeText(text, self.canvas.width / 2, 60);
      g.fillStyle = e.team === 'blue' ? c.blue : c.yellow;
      g.fillText(text, self.canvas.width / 2, 60);
      g.restore();
    });
    if (smp.gap) {
      this.label(g, this.ft.length ? 'no tracked samples at this time' : 'no tracked samples in this match',
                 [10, this.canvas.height - 12], '#ffffff');
    }
    this.updateControls();
  };

  Replay.prototype.updateControls = function () {
    var pct = (100 * this.t / this.duration).toFixed(3) + '%';
    for (var k = 0; k < this.cursors.length; k++) this.cursors[k].style.left = pct;
    this.timeText.textContent = clock(this.t) + ' / ' + clock(this.duration);
    this.playButton.textContent = this.playing ? 'pause' : 'play';
    this.scrub.setAttribute('aria-valuenow', this.t.toFixed(1));
    this.link.setAttribute('href', this.permalink());
  };

  Replay.prototype.permalink = function () {
    return '#match=' + this.match + '&t=' + this.t.toFixed(1);
  };

  Replay.prototype.storeLink = function () {
    try {
      history.replaceState(null, '', this.permalink());
    } catch (e) {
      // A page opened where the address cannot change (some viewers of local files): the link still shows it.
    }
    this.linkStored = performance.now();
  };

  Replay.prototype.seek = function (t) {
    this.t = Math.min(Math.max(0, t), this.duration);
    this.playFrom = this.t;
    this.playWall = performance.now();
    this.render();
    this.storeLink();
  };

  Replay.prototype.step = function (dir) {
    this.pause();
    var i = this.frameAt(this.t);
    if (dir > 0) {
      if (i + 1 < this.ft.length) this.seek(this.ft[i + 1]);
    } else if (i >= 0) {
      this.seek(this.ft[i] < this.t - 1e-6 ? this.ft[i] : (i > 0 ? this.ft[i - 1] : 0));
    }
  };

  // While playing, t follows the wall clock from where play (or the last speed change) began; drawn at every
  // animation frame, and from a timer as well when animation frames do not come (a hidden tab, a headless browser).
  Replay.prototype.advance = function () {
    if (!this.playing) return;
    this.t = Math.min(this.duration, this.playFrom + (performance.now() - this.playWall) / 1000 * this.speed);
    if (this.t >= this.duration) this.stopTimers();
  };

  Replay.prototype.stopTimers = function () {
    this.playing = false;
    cancelAnimationFrame(this.raf);
    clearInterval(this.timer);
  };

  Replay.prototype.play = function () {
    if (this.playing) return;
    if (this.t >= this.duration) this.t = 0;
    this.playing = true;
    this.playFrom = this.t;
    this.playWall = performance.now();
    var self = this, drawn = performance.now();
    function frame() {
      self.advance();
      self.render();
      drawn = performance.now();
      if (performance.now() - self.linkStored > 1000 || !self.playing) self.storeLink();
      cancelAnimationFrame(self.raf);
      if (self.playing) self.raf = requestAnimationFrame(frame);
    }
    this.raf = requestAnimationFrame(frame);
    this.timer = setInterval(function () {
      if (performance.now() - drawn > 150) frame();
    }, 100);
    this.render();
  };

  Replay.prototype.pause = function () {
    if (!this.playing) return;
    this.advance();
    this.stopTimers();
    this.render();
    this.storeLink();
  };

  Replay.prototype.setSpeed = function (x) {
    this.advance();
    this.playFrom = this.t;
    this.playWall = performance.now();
    this.speed = x;
    this.speedSelect.value = String(x);
    this.render();
  };

  Replay.prototype.changeSpeed = function (dir) {
    var k = kSpeeds.indexOf(this.speed);
    k = Math.min(kSpeeds.length - 1, Math.max(0, (k < 0 ? 2 : k) + dir));
    this.setSpeed(kSpeeds[k]);
  };

  Replay.prototype.bindControls = function () {
    var self = this, root = this.root;
    function engage() { active = self; }
    root.addEventListener('pointerdown', engage);
    root.addEventListener('focusin', engage);
    root.addEventListener('click', function (e) {
      var target = e.target.closest('[data-action], [data-t], .rp-track');
      if (!target || !root.contains(target)) return;
      var action = target.getAttribute('data-action');
      if (action === 'play') { if (self.playing) self.pause(); else self.play(); return; }
      if (action === 'back') { self.seek(self.t - 5); return; }
      if (action === 'forward') { self.seek(self.t + 5); return; }
      if (action === 'frame-back') { self.step(-1); return; }
      if (action === 'frame-forward') { self.step(1); return; }
      if (action) return;
      if (target.hasAttribute('data-t')) { self.seek(parseFloat(target.getAttribute('data-t'))); return; }
      if (target.classList.contains('rp-scrub')) return;
      self.seek(self.trackTime(target, e.clientX));
    });
    this.speedSelect.addEventListener('change', function () { self.setSpeed(parseFloat(self.speedSelect.value)); });
    var dragging = false;
    this.scrub.addEventListener('pointerdown', function (e) {
      dragging = true;
      if (self.scrub.setPointerCapture) self.scrub.setPointerCapture(e.pointerId);
      self.seek(self.trackTime(self.scrub, e.clientX));
    });
    this.scrub.addEventListener('pointermove', function (e) {
      if (dragging) self.seek(self.trackTime(self.scrub, e.clientX));
    });
    this.scrub.addEventListener('pointerup', function () { dragging = false; });
    this.scrub.addEventListener('pointercancel', function () { dragging = false; });
  };

  Replay.prototype.trackTime = function (track, clientX) {
    var box = track.getBoundingClientRect();
    return box.width > 0 ? (clientX - box.left) / box.width * this.duration : this.t;
  };

  function onKey(e) {
    if (!active || e.altKey || e.ctrlKey || e.metaKey) return;
    var tag = e.target && e.target.tagName;
    if (tag === 'INPUT' || tag === 'TEXTAREA' || (tag === 'SELECT' && e.key !== ' ')) return;
    // A focused button (play, a timeline entry) takes space and Enter itself, as a click.
    if (tag === 'BUTTON' && (e.key === ' ' || e.key === 'Enter')) return;
    var box = active.root.getBoundingClientRect();
    if (box.bottom < 0 || box.top > window.innerHeight) return;
    var r = active, handled = true;
    switch (e.key) {
      case ' ': if (r.playing) r.pause(); else r.play(); break;
      case 'ArrowLeft': r.seek(r.t - 5); break;
      case 'ArrowRight': r.seek(r.t + 5); break;
      case ',': r.step(-1); break;
      case '.': r.step(1); break;
      case 'ArrowUp': r.changeSpeed(1); break;
      case 'ArrowDown': r.changeSpeed(-1); break;
      default: handled = false;
    }
    if (handled) e.preventDefault();
  }

  function fromHash(scroll) {
    var m = /^#match=(\d+)&t=([0-9.]+)$/.exec(location.hash);
    if (!m || !replays[m[1]]) return;
    var r = replays[m[1]];
    active = r;
    r.pause();
    r.seek(parseFloat(m[2]));
    if (scroll) r.root.scrollIntoView();
  }

  function replayOf(match) {
    if (match === undefined || match === null) return replays[order[0]];
    var r = replays[String(match)];
    if (!r) throw new Error('kickscopeReplay: no replay of match ' + match);
    return r;
  }

  document.querySelectorAll('.replay').forEach(function (root) {
    var r = new Replay(root);
    replays[String(r.match)] = r;
    order.push(String(r.match));
  });
  document.addEventListener('keydown', onKey);
  window.addEventListener('hashchange', function () { fromHash(true); });
  fromHash(true);

  window.kickscopeReplay = {
    matches: function () { return order.map(Number); },
    state: function (match) { return replayOf(match).state(); },
    seek: function (match, t) { replayOf(match).seek(t); return replayOf(match).state(); },
    play: function (match) { replayOf(match).play(); },
    pause: function (match) { replayOf(match).pause(); },
    setSpeed: function (match, x) { replayOf(match).setSpeed(x); },
    toPx: function (match, x, y) { return replayOf(match).toPx(x, y); }
  };
})();
)js";

const char* const kTableSortScript = R"js(
document.querySelectorAll('table.sortable').forEach(function (table) {
  var header = table.rows[0];
  if (!header) return;
  Array.prototype.forEach.call(header.cells, function (th, col) {
    th.title = 'sort by this column';
    th.addEventListener('click', function () {
      var dir = th.getAttribute('data-dir') === 'asc' ? 'desc' : 'asc';
      Array.prototype.forEach.call(header.cells, function (h) { h.removeAttribute('data-dir'); });
      th.setAttribute('data-dir', dir);
      var rows = Array.prototype.slice.call(table.rows, 1);
      function key(r) {
        var c = r.cells[col];
        if (!c) return '';
        var v = c.getAttribute('data-sort');
        return v !== null ? v : c.textContent.trim();
      }
      var numeric = rows.every(function (r) { var k = key(r); return k === '-' || !isNaN(parseFloat(k)); });
      rows.sort(function (a, b) {
        var x = key(a), y = key(b), c;
        if (numeric) {
          x = parseFloat(x);
          y = parseFloat(y);
          c = (isNaN(x) ? -Infinity : x) - (isNaN(y) ? -Infinity : y);
          if (isNaN(c)) c = 0;
        } else {
          c = x.localeCompare(y);
        }
        return dir === 'asc' ? c : -c;
      });
      rows.forEach(function (r) { r.parentNode.appendChild(r); });
    });
  });
});
)js";

}  // namespace kickscope::reports::detail
