// A class that follows along (server/follow.py): the instructor's page opens a class and
// publishes what it shows after each change; a page opened with the class link (?follow=ID)
// receives each new state over its own WebSocket.

const KEY_STORE = "pathlab.class";          // sessionStorage: a reload keeps the class and its link
const PUBLISH_DELAY_MS = 80;                 // a burst of changes is sent once

/** The class this tab leads, opened on the server the first time: { id, key }. */
export async function openClass() {
  const kept = JSON.parse(sessionStorage.getItem(KEY_STORE) || "null");
  if (kept?.id && kept?.key) return kept;
  const res = await fetch("/api/class", { method: "POST" });
  if (!res.ok) throw new Error(`the server opened no class (${res.status})`);
  const c = await res.json();
  sessionStorage.setItem(KEY_STORE, JSON.stringify(c));
  return c;
}

export const hasKeptClass = () => Boolean(sessionStorage.getItem(KEY_STORE));

export const classLink = (id) => `${location.origin}${location.pathname}?follow=${encodeURIComponent(id)}`;

/** A publisher: publish(state) sends the newest state once changes settle; onError(text, ended)
 * says why one was refused (ended: the server knows the class no more, e.g. it restarted). */
export function publisher(cls, onError) {
  let timer = null, latest = null, sent = null;
  const flush = async () => {
    timer = null;
    const body = JSON.stringify({ key: cls.key, state: latest });
    if (body === sent) return;
    sent = body;
    try {
      const res = await fetch(`/api/class/${encodeURIComponent(cls.id)}`, { method: "PUT", body,
        headers: { "Content-Type": "application/json" } });
      if (res.status === 404) { sessionStorage.removeItem(KEY_STORE); onError("the class has ended: open a new class link", true); }
      else if (!res.ok) onError(`class update refused: ${(await res.json()).detail}`, false);
    } catch (e) {
      sent = null;
      onError(`class update failed: ${e}`, false);
    }
  };
  return (state) => {
    latest = state;
    if (!timer) timer = setTimeout(flush, PUBLISH_DELAY_MS);
  };
}

/** Follow class id: onState(state) for every state, onStatus(text, ok, gone) for the connection
 * (gone: the server has no such class, or it ended). Returns stop(). A lost connection is
 * retried; a class that is gone is not. */
export function follow(id, onState, onStatus) {
  let ws = null, stopped = false, delay = 500;
  const open = () => {
    ws = new WebSocket(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/follow/${encodeURIComponent(id)}`);
    ws.onopen = () => { delay = 500; onStatus("following the instructor", true); };
    ws.onmessage = (ev) => {
      const msg = JSON.parse(ev.data);
      if (msg.type === "class_state") onState(msg);
      else if (msg.type === "error") { stopped = true; onStatus(`class link: ${msg.message}`, false, true); }
    };
    ws.onclose = () => {
      if (stopped) return;
      onStatus("following: connection lost, retrying", false);
      setTimeout(open, delay);
      delay = Math.min(2 * delay, 5000);
    };
  };
  open();
  return () => { stopped = true; ws?.close(); };
}
