// The sampling lab's 3-D view of directions on the unit sphere: drag to turn it, "from
// above" to look down the normal (the lab's 2-D view: x, y of ω). The local frame's normal
// is +z; the equator (the surface's plane) and, for a BSDF, the view direction ωo are drawn.
// Points on the far side of the sphere are dimmer.

const TURN = 0.01;                 // radians a pixel of drag turns the sphere
const TILT = 1.1;                  // the first view: tilted this far from above (radians)

/** v turned by yaw about z, then pitch about the screen's x axis: [x, y, depth]. */
function turned([x, y, z], yaw, pitch) {
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const x1 = c * x - s * y, y1 = s * x + c * y;
  const cp = Math.cos(pitch), sp = Math.sin(pitch);
  return [x1, cp * y1 + sp * z, -sp * y1 + cp * z];
}

export function sphereView(canvas) {
  const view = { yaw: -0.6, pitch: TILT, directions: null, wo: null };

  function draw() {
    const ctx = canvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const c = canvas.width / 2, r = canvas.width / 2 - 10;
    const at = (p) => [c + r * p[0], c - r * p[1]];
    ctx.strokeStyle = "#3a3f47";
    ctx.beginPath();
    ctx.arc(c, c, r, 0, 2 * Math.PI);
    ctx.stroke();
    // the equator (the surface) and the normal
    for (let k = 0; k < 96; k++) {
      const a0 = 2 * Math.PI * k / 96, a1 = 2 * Math.PI * (k + 1) / 96;
      const p0 = turned([Math.cos(a0), Math.sin(a0), 0], view.yaw, view.pitch), p1 = turned([Math.cos(a1), Math.sin(a1), 0], view.yaw, view.pitch);
      ctx.strokeStyle = p0[2] >= 0 ? "#6b7380" : "#30353c";
      ctx.beginPath(); ctx.moveTo(...at(p0)); ctx.lineTo(...at(p1)); ctx.stroke();
    }
    const n = turned([0, 0, 1], view.yaw, view.pitch);
    ctx.strokeStyle = "#9aa3ad";
    ctx.beginPath(); ctx.moveTo(c, c); ctx.lineTo(...at(n)); ctx.stroke();
    const pts = view.directions;
    if (pts) {
      const [xs, ys, zs] = pts;
      for (let pass = 0; pass < 2; pass++) {           // the far side first, dimmer
        ctx.fillStyle = pass ? "#56b4e9" : "rgba(86, 180, 233, 0.25)";
        for (let i = 0; i < xs.length; i++) {
          const p = turned([xs[i], ys[i], zs[i]], view.yaw, view.pitch);
          if ((p[2] >= 0) !== Boolean(pass)) continue;
          const [px, py] = at(p);
          ctx.fillRect(px - 1, py - 1, 2, 2);
        }
      }
    }
    if (view.wo) {                                       // ωo, the direction the light leaves towards
      const w = turned(view.wo, view.yaw, view.pitch);
      ctx.strokeStyle = "#e69f00"; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(c, c); ctx.lineTo(...at(w)); ctx.stroke();
      ctx.lineWidth = 1;
      ctx.fillStyle = "#e69f00";
      ctx.fillText("ωo", ...at(w.map((v) => v * 1.05)));
    }
  }

  let drag = null;
  canvas.addEventListener("pointerdown", (ev) => {
    drag = { x: ev.clientX, y: ev.clientY };
    try { canvas.setPointerCapture(ev.pointerId); } catch (e) { /* gone */ }
  });
  canvas.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    view.yaw += (ev.clientX - drag.x) * TURN;
    view.pitch = Math.max(-Math.PI, Math.min(Math.PI, view.pitch + (ev.clientY - drag.y) * TURN));
    drag = { x: ev.clientX, y: ev.clientY };
    draw();
  });
  const end = () => { drag = null; };
  canvas.addEventListener("pointerup", end);
  canvas.addEventListener("pointercancel", end);

  return {
    view,
    show(directions, wo) { view.directions = directions; view.wo = wo; draw(); },
    fromAbove() { view.yaw = 0; view.pitch = 0; draw(); },
    tilted() { view.yaw = -0.6; view.pitch = TILT; draw(); },
  };
}
