/**
 * The room page's connection: opens the RoomConnection (this deployment's other relays, the
 * private room's passcode, the chosen profile and its proof) and wires what it reports into the
 * world state, the renderer's avatars, the HUD and the voice session.
 * @module web/app/room-connection-wiring
 */
import { RoomConnection } from '../net/room-connection.js';
import { chosenProfile, tokenFor } from '../fit/profile-client.js';
import { profileJoinProof } from '../../protocol/profile-proof.js';
import { passcodeKey } from '../../protocol/storage-keys.js';
import { askPasscode } from '../ui/passcode-prompt.js';
import { PAGE_MARKS, markOnce } from './page-marks.js';

/**
 * Creates the connection (not yet connected) and sets `ctx.conn`.
 * @param {import('./room-app.js').RoomContext} ctx reads room, name, world
 * @returns {Promise<RoomConnection>}
 */
export async function openRoomConnection(ctx) {
  const { room, name, world } = ctx;
  const wsUrl = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
  // A private room's passcode comes from the lobby (kept for this tab only, never in the URL).
  const passcode = sessionStorage.getItem(passcodeKey(room)) ?? '';
  ctx.conn = new RoomConnection({
    url: wsUrl,
    alternates: await clusterRelays(),
    room,
    name,
    passcode,
    ...await ownProfile(),
    currentState: () => ({
      position: world.self.position,
      heading: world.self.heading,
      expression: { emotion: world.self.expression.emotion, intensity: world.self.expression.intensity },
      look: world.self.look,
      muted: world.self.muted,
    }),
  });
  return ctx.conn;
}

/**
 * Listens to `ctx.conn` (welcome, peers joining and leaving, their states, expressions, looks
 * and mute states, chat and reactions, the connection status), connects, and closes the
 * connection when the page goes.
 * @param {import('./room-app.js').RoomContext} ctx reads conn, name, world, renderer, hud, chat,
 *   people, refreshPeople, and (when the events come) loadProfile and voice
 */
export function wireRoomConnection(ctx) {
  const { conn, name, world, renderer, hud } = ctx;
  conn.on('welcome', (w) => {
    markOnce(PAGE_MARKS.joined);
    const now = performance.now();
    const { removed } = world.applySnapshot(w.selfId, w.users, now);
    for (const id of removed) renderer.removeAvatar(id);
    for (const id of [...renderer.avatars.keys()]) if (id !== w.selfId) renderer.removeAvatar(id);
    renderer.addAvatar(w.selfId, name, true, world.self.look);
    ctx.voice?.retainSpeakers(new Set(world.peers.keys()));
    ctx.loadProfile(w.selfId, conn.profileId);
    for (const p of world.peers.values()) {
      renderer.addAvatar(p.id, p.name, false, p.look);
      ctx.loadProfile(p.id, w.users.find((u) => u.id === p.id)?.profileId);
    }
    ctx.refreshPeople();
  });
  conn.on('peerJoined', (u) => {
    if (u.id === world.self.id) return;
    const peer = world.addPeer(u, performance.now());
    renderer.addAvatar(u.id, u.name, false, peer.look);
    ctx.loadProfile(u.id, u.profileId);
    ctx.people.joined(peer);
  });
  conn.on('peerLeft', (id) => {
    const gone = world.peers.get(id);
    if (gone) ctx.people.left(gone);
    world.removePeer(id);
    renderer.removeAvatar(id);
    ctx.refreshPeople();
  });
  conn.on('state', (s) => world.applyState(s, performance.now()));
  conn.on('expression', (e) => {
    world.applyExpression(e, performance.now());
    ctx.refreshPeople();
  });
  conn.on('presence', (p) => {
    if (!world.applyPresence(p)) return;
    renderer.setLook(p.id, world.peers.get(p.id).look);
    ctx.refreshPeople();
  });
  conn.on('chat', (c) => {
    const m = world.addChat(c.id, c.text, performance.now());
    // Shown under the label the people panel gives the sender: two Aikos' messages read 'Aiko #3'
    // and 'Aiko #5', as their balloons do.
    if (m) ctx.chat.add({ name: ctx.people?.labels().get(c.id) ?? m.name, text: m.text, self: false });
  });
  conn.on('reaction', (r) => world.addReaction(r.id, r.emoji, performance.now()));
  conn.on('status', (s) => {
    // A private room's link without (or with a wrong) passcode asks for it instead of ending there.
    if (s.code === 'ERR_PASSCODE') {
      askPasscode({
        root: document.getElementById('hud'),
        room: ctx.room,
        wrong: Boolean(conn.passcode),
        onPasscode: (passcode) => {
          sessionStorage.setItem(passcodeKey(ctx.room), passcode);
          conn.passcode = passcode;
          conn.connect();
        },
      });
      return;
    }
    hud.setStatus(s);
  });
  conn.on('error', (e) => console.warn(`server: ${e.message}`));
  conn.connect();
  // Leaving the page says goodbye, so the others see you go at once (a lost connection instead
  // keeps your seat for a while).
  window.addEventListener('pagehide', () => conn.close());
}

/** WebSocket URLs of the other relays of this deployment (empty for a single server). */
async function clusterRelays() {
  try {
    const r = await fetch('/cluster.json');
    return r.ok ? (await r.json()).relays : [];
  } catch {
    return [];
  }
}

/**
 * The chosen profile and the proof that this browser may wear it (protocol/profile-proof.js, from
 * the owner token it holds); none when it holds no token for it or cannot compute the proof.
 * @returns {Promise<{profileId: string, profileProof: string}>}
 */
async function ownProfile() {
  const profileId = chosenProfile() ?? '';
  if (!profileId) return { profileId: '', profileProof: '' };
  const token = tokenFor(profileId);
  if (!token) {
    console.warn(`profile ${profileId} was made in another browser: joining with the standard face`);
    return { profileId: '', profileProof: '' };
  }
  try {
    return { profileId, profileProof: await profileJoinProof(profileId, token) };
  } catch (err) {
    console.warn(`profile ${profileId}: ${err.message}`);
    return { profileId: '', profileProof: '' };
  }
}
