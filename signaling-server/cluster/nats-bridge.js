import { connect } from 'nats';
import { MsgType, ProtocolError } from '../../protocol/wire.js';
import {
  ClusterKind, clusterSubjects, decodeClusterMessage, encodeHello, encodeClusterJoin, encodeClusterLeave,
  encodeBeat, encodeRoomSettings, encodeClusterRelay,
} from '../../protocol/cluster.js';
import { RemoteMember } from '../room.js';

/**
 * Several relay processes serving the same rooms through NATS. Each relay publishes what its own
 * clients do and subscribes to the rooms its clients are in; members of other relays appear in a
 * room as RemoteMembers and their messages go through the same interest management as local ones.
 *
 * Subjects and the message layout are protocol/cluster.js (docs/protocol.md, "Relay-to-relay
 * messages"). Every message from NATS is untrusted: it is decoded with the same validation as a
 * client frame, inside a try per message; what fails is counted in `stats.cluster.dropped` (by code
 * in `stats.cluster.droppedBy`) and logged, and the reader carries on (issue 16 item 3).
 *
 * A private room's settings (its passcode hash) are the cluster's, not one relay's (issue 16
 * item 4): the first member of a room on a relay waits for `roomSettings` (a NATS request answered
 * by any relay holding the room) before it is admitted, and two relays that created the same room
 * at once settle on the older settings (ROOM messages; ties go to the lower relay id).
 */

/** A relay not heard for this long is taken for dead: its members leave the room. */
export const RELAY_TIMEOUT_MS = 3000;
const BEAT_INTERVAL_MS = 1000;
/** Dropped messages are logged at most once per this interval (with a count of the rest). */
const DROP_LOG_INTERVAL_MS = 1000;

const cellOf = (x, z, size) => [Math.floor(x / size), Math.floor(z / size)];

/** Whether settings `a` (from relay `aRelay`) win over `b` (from `bRelay`): older first, then lower relay id. */
export function settingsWin(a, aRelay, b, bRelay) {
  return a.createdAtMs < b.createdAtMs || (a.createdAtMs === b.createdAtMs && aRelay < bRelay);
}

const sameHash = (a, b) => (a === null && b === null) || (a !== null && b !== null && Buffer.compare(Buffer.from(a), Buffer.from(b)) === 0);

/**
 * @param {object} opts
 * @param {string} opts.servers NATS URL(s), e.g. 'nats://127.0.0.1:4222'
 * @param {number} opts.relayId this relay's id (unique in the cluster)
 * @param {import('../room.js').RoomRegistry} opts.rooms
 * @param {object} opts.limits
 * @param {object} opts.stats
 * @param {(m:string) => void} opts.log
 * @param {{user?:string, pass?:string, token?:string}} [opts.auth={}] NATS credentials
 *   (config.js natsAuthFromEnv: CYBERSPACE_NATS_USER / CYBERSPACE_NATS_PASSWORD or CYBERSPACE_NATS_TOKEN)
 */
export async function createNatsBridge({ servers, relayId, rooms, limits, stats, log, auth = {} }) {
  const nc = await connect({ servers, name: `cyberspace-relay-${relayId}`, maxReconnectAttempts: -1, ...auth });
  log(`cluster: relay ${relayId} connected to NATS at ${servers}${auth.user ? ` as ${auth.user}` : auth.token ? ' with a token' : ''}`);
  stats.cluster = { published: 0, received: 0, remoteJoins: 0, remoteTimeouts: 0, dropped: 0, droppedBy: {}, settingsRequests: 0, settingsConflicts: 0 };
  /** Per room: the room subscription, the settings responder and the audio-cell subscriptions. */
  const subs = new Map();
  /** Last time each relay was heard, per room. */
  const heard = new Map();
  let lastDropLogMs = -Infinity;
  let unloggedDrops = 0;

  const publish = (subject, bytes) => {
    nc.publish(subject, bytes);
    stats.cluster.published++;
  };

  /** Counts and logs a message that was not applied. */
  function drop(code, detail) {
    stats.cluster.dropped++;
    stats.cluster.droppedBy[code] = (stats.cluster.droppedBy[code] ?? 0) + 1;
    const now = performance.now();
    if (now - lastDropLogMs < DROP_LOG_INTERVAL_MS) {
      unloggedDrops++;
      return;
    }
    log(`cluster: dropped a message from NATS: ${code} (${String(detail).slice(0, 200)})${unloggedDrops ? `; ${unloggedDrops} more dropped since the last report` : ''}`);
    lastDropLogMs = now;
    unloggedDrops = 0;
  }

  /** A subscription callback that can never throw into the NATS reader. */
  const reader = (handle) => (err, m) => {
    if (err) {
      log(`cluster: subscription error ${err.message}`);
      return;
    }
    try {
      handle(m);
    } catch (e) {
      if (e instanceof ProtocolError) drop(e.code, e.detail || e.message);
      else {
        drop('internal', e.message);
        log(`cluster: internal error on a NATS message: ${e.stack ?? e}`);
      }
    }
  };

  const settingsOf = (room) => ({ createdAtMs: room.createdAtMs, passcodeHash: room.passcodeHash });

  function roomSubs(room) {
    let s = subs.get(room.name);
    if (!s) {
      s = {
        main: nc.subscribe(clusterSubjects.room(room.name), { callback: reader((m) => onMessage(room.name, m.data)) }),
        // Any relay holding the room answers a newcomer relay's settings request.
        settings: nc.subscribe(clusterSubjects.settings(room.name), {
          callback: reader((m) => {
            const r = rooms.rooms.get(room.name);
            if (r && r.members.size > 0) m.respond(encodeRoomSettings(relayId, settingsOf(r)));
          }),
        }),
        cells: new Map(),
      };
      subs.set(room.name, s);
      publish(clusterSubjects.room(room.name), encodeHello(relayId));
      // Two relays may have created the room at the same moment: both settle on the older settings.
      publish(clusterSubjects.room(room.name), encodeRoomSettings(relayId, settingsOf(room)));
    }
    return s;
  }

  /** Subscribes to exactly the audio cells within hearing of this relay's clients in the room. */
  function updateCells(room) {
    const s = subs.get(room.name);
    if (!s) return;
    const size = limits.hearingRadiusM;
    const want = new Set();
    for (const m of room.members.values()) {
      const [cx, cz] = cellOf(m.position[0], m.position[2], size);
      for (let dx = -1; dx <= 1; dx++) for (let dz = -1; dz <= 1; dz++) want.add(`${cx + dx}.${cz + dz}`);
    }
    for (const [key, sub] of s.cells) if (!want.has(key)) { sub.unsubscribe(); s.cells.delete(key); }
    for (const key of want) {
      if (s.cells.has(key)) continue;
      const [cx, cz] = key.split('.').map(Number);
      s.cells.set(key, nc.subscribe(clusterSubjects.audio(room.name, cx, cz), { callback: reader((m) => onMessage(room.name, m.data)) }));
    }
  }

  /**
   * Settings of another relay for a room this relay holds: adopted when they win; then local members
   * who did not give the winning passcode are refused (they were let in by the losing settings).
   */
  function onSettings(room, settings, from) {
    const mine = settingsOf(room);
    if (mine.createdAtMs === settings.createdAtMs && sameHash(mine.passcodeHash, settings.passcodeHash)) return;
    if (!settingsWin(settings, from, mine, relayId)) {
      if (!sameHash(mine.passcodeHash, settings.passcodeHash)) {
        stats.cluster.settingsConflicts++;
        publish(clusterSubjects.room(room.name), encodeRoomSettings(relayId, mine)); // ours win: tell the loser
      }
      return;
    }
    if (!sameHash(mine.passcodeHash, settings.passcodeHash)) stats.cluster.settingsConflicts++;
    room.adoptSettings(settings);
    log(`cluster: room ${room.name} takes relay ${from}'s settings (${settings.passcodeHash ? 'private' : 'public'})`);
    for (const member of [...room.members.values()]) {
      if (!room.admitsHash(member.passcodeHash)) member.fail('ERR_PASSCODE', `room ${room.name} was made private on another relay first`);
    }
  }

  function onMessage(roomName, data) {
    const m = decodeClusterMessage(data, limits);
    const from = m.relayId;
    if (from === relayId) return;
    stats.cluster.received++;
    const room = rooms.rooms.get(roomName);
    if (!room) return;
    let beats = heard.get(roomName);
    if (!beats) heard.set(roomName, (beats = new Map()));
    beats.set(from, Date.now());
    switch (m.kind) {
      case ClusterKind.HELLO:
        // A relay has just joined this room: tell it who is here and what the room's settings are.
        publish(clusterSubjects.room(roomName), encodeRoomSettings(relayId, settingsOf(room)));
        for (const member of room.members.values()) publish(clusterSubjects.room(roomName), encodeClusterJoin(relayId, member.record()));
        return;
      case ClusterKind.ROOM:
        onSettings(room, m.settings, from);
        return;
      case ClusterKind.JOIN: {
        const known = room.members.get(m.user.id) ?? room.remote.get(m.user.id);
        if (known) {
          if (known.relayId !== from) throw new ProtocolError('ERR_BAD_VALUE', `JOIN of user ${m.user.id} from relay ${from}, which is not that user's relay`);
          return; // a repeat (answers to another relay's HELLO)
        }
        if (room.size >= limits.maxUsersPerRoom) throw new ProtocolError('ERR_ROOM_FULL', `room ${roomName}: ${room.size} of ${limits.maxUsersPerRoom}`);
        room.addRemote(new RemoteMember(m.user, from, limits, stats));
        stats.cluster.remoteJoins++;
        return;
      }
      case ClusterKind.LEAVE: {
        const member = room.remote.get(m.id);
        if (member && member.relayId !== from) throw new ProtocolError('ERR_BAD_VALUE', `LEAVE of user ${m.id} from relay ${from}, which is not that user's relay`);
        room.removeRemote(m.id);
        return;
      }
      case ClusterKind.BEAT: {
        const ids = new Set(m.ids);
        // A leave that was lost: drop members of that relay it no longer lists.
        for (const member of [...room.remote.values()]) if (member.relayId === from && !ids.has(member.id)) room.removeRemote(member.id);
        return;
      }
      case ClusterKind.RELAY: {
        const sender = room.remote.get(m.senderId);
        if (!sender) return; // its JOIN is still on the way
        if (sender.relayId !== from) throw new ProtocolError('ERR_BAD_VALUE', `message of user ${m.senderId} from relay ${from}, which is not that user's relay`);
        if (m.type === MsgType.STATE) {
          sender.position = m.decoded.position;
          sender.heading = m.decoded.heading;
        } else if (m.type === MsgType.EXPRESSION) {
          sender.expression = m.decoded;
        } else if (m.type === MsgType.PRESENCE) {
          sender.look = m.decoded.look;
          sender.muted = m.decoded.muted;
        } else if (m.type === MsgType.CHAT || m.type === MsgType.REACTION) {
          // Nothing to keep: relayed as they come.
        } else {
          sender.position = [m.x, sender.position[1], m.z];
        }
        room.relay(m.type, sender, m.payload, performance.now());
        return;
      }
      default:
        throw new ProtocolError('ERR_UNKNOWN_TYPE', `relay message kind ${m.kind}`);
    }
  }

  const beatTimer = setInterval(() => {
    const now = Date.now();
    for (const room of rooms.rooms.values()) {
      if (!subs.has(room.name)) continue;
      publish(clusterSubjects.room(room.name), encodeBeat(relayId, room.members.keys()));
      // Members of relays that went silent (killed, cut off) leave the room.
      const beats = heard.get(room.name) ?? new Map();
      for (const m of [...room.remote.values()]) {
        const last = beats.get(m.relayId) ?? 0;
        if (now - last > RELAY_TIMEOUT_MS) {
          room.removeRemote(m.id);
          stats.cluster.remoteTimeouts++;
        }
      }
    }
  }, BEAT_INTERVAL_MS);

  const bridge = {
    relayId,
    /**
     * The cluster's settings for a room this relay does not hold yet: asked of the relays that hold
     * it (the first answer wins: they agree). Resolves null when no relay holds it (NATS answers
     * "no responders" at once), so the joining member creates it.
     * @param {string} roomName
     * @returns {Promise<{createdAtMs:number, passcodeHash:Uint8Array|null}|null>}
     * @throws {ProtocolError} ERR_CLUSTER_UNAVAILABLE when NATS does not answer within
     *   clusterSettingsTimeoutMs (the join is refused: it cannot be told whether the room is private)
     */
    async roomSettings(roomName) {
      stats.cluster.settingsRequests++;
      let reply;
      try {
        reply = await nc.request(clusterSubjects.settings(roomName), encodeHello(relayId), { timeout: limits.clusterSettingsTimeoutMs });
      } catch (err) {
        if (err.code === '503') return null; // no responders: no relay holds the room
        throw new ProtocolError('ERR_CLUSTER_UNAVAILABLE', `room ${roomName}: ${err.code ?? err.message}`);
      }
      try {
        const m = decodeClusterMessage(reply.data, limits);
        if (m.kind !== ClusterKind.ROOM) throw new ProtocolError('ERR_UNKNOWN_TYPE', `settings answer of kind ${m.kindName}`);
        return m.settings;
      } catch (e) {
        drop(e.code ?? 'internal', e.detail || e.message);
        throw new ProtocolError('ERR_CLUSTER_UNAVAILABLE', `room ${roomName}: unreadable settings answer`);
      }
    },
    /** @param {import('../room.js').Room} room @param {import('../client-session.js').ClientSession} session */
    localJoin(room, session) {
      roomSubs(room);
      publish(clusterSubjects.room(room.name), encodeClusterJoin(relayId, session.record()));
      updateCells(room);
    },
    localLeave(room, id) {
      publish(clusterSubjects.room(room.name), encodeClusterLeave(relayId, id));
      updateCells(room);
    },
    localRelay(room, type, session, payload) {
      if (!subs.has(room.name)) return;
      const [x, , z] = session.position;
      const bytes = encodeClusterRelay(relayId, type, session.id, session.position, payload);
      if (type === MsgType.AUDIO) {
        const [cx, cz] = cellOf(x, z, limits.hearingRadiusM);
        publish(clusterSubjects.audio(room.name, cx, cz), bytes);
      } else {
        publish(clusterSubjects.room(room.name), bytes);
        if (type === MsgType.STATE) {
          // Re-subscribe only when a client crossed into another audio cell.
          const cell = cellOf(x, z, limits.hearingRadiusM).join('.');
          if (session.audioCell !== cell) {
            session.audioCell = cell;
            updateCells(room);
          }
        }
      }
    },
    roomReleased(room) {
      const s = subs.get(room.name);
      if (!s) return;
      s.main.unsubscribe();
      s.settings.unsubscribe();
      for (const sub of s.cells.values()) sub.unsubscribe();
      subs.delete(room.name);
      heard.delete(room.name);
    },
    async close() {
      clearInterval(beatTimer);
      await nc.drain().catch(() => nc.close());
    },
  };
  rooms.bridge = bridge;
  return bridge;
}
