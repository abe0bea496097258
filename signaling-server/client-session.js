import {
  MsgType, ErrorCode, ProtocolError, EMOTIONS,
  decodeFrame, decodeJoin, decodeState, decodeExpression, decodePing, decodeMouth, decodeAudio, decodeMediaAttach,
  decodePresence, decodeChat, decodeReaction, encodePresence,
  encodeFrame, encodeMessage, encodeWelcome, encodeError, encodePong, encodeState, encodeExpression, encodeMediaReady,
  normaliseName, isValidRoomName, checkInWorld, checkGaze,
} from '../protocol/wire.js';
import { randomBytes } from 'node:crypto';
import { DEFAULT_LOOK } from '../protocol/look.js';
import { TokenBucket } from './rate-limiter.js';
import { hashPasscode } from './room.js';
import { addressKey } from './admission.js';

/** Highest emotion id: the six basic emotions and neutral, then custom ones. */
export const MAX_EMOTION_ID = 255;

const KNOWN_TYPES = new Set(Object.values(MsgType));
const CLIENT_TYPES = new Set([MsgType.JOIN, MsgType.STATE, MsgType.EXPRESSION, MsgType.MOUTH, MsgType.AUDIO, MsgType.PING, MsgType.MEDIA_ATTACH, MsgType.PRESENCE, MsgType.CHAT, MsgType.REACTION]);
/** What a media connection (after MEDIA_ATTACH) may send. */
const MEDIA_TYPES = new Set([MsgType.MOUTH, MsgType.AUDIO, MsgType.PING]);

/**
 * One WebSocket connection: validates what the client sends, keeps its user record, and
 * queues what it must receive until the next bundle flush.
 */
export class ClientSession {
  /**
   * @param {object} opts
   * @param {import('ws').WebSocket} opts.ws
   * @param {number} opts.id server-assigned id
   * @param {typeof import('../protocol/wire.js').DEFAULT_LIMITS} opts.limits
   * @param {import('./room.js').RoomRegistry} opts.rooms
   * @param {object} opts.stats shared counters
   * @param {(msg: string) => void} opts.log
   * @param {import('./admission.js').Admission} [opts.admission] passcode back-off (none: no back-off)
   * @param {string} [opts.address] the client's remote address
   * @param {(profileId: string, proof: string) => boolean} [opts.profileProofMatches] whether a
   *   JOIN's profileProof lets it wear profileId (the profile store's joinProofMatches); none: every
   *   JOIN with a profile is refused
   * @param {() => number} [opts.now=performance.now] clock in ms of the rate limits and of interest
   *   management (injectable for tests)
   */
  constructor({ ws, id, limits, rooms, stats, log, admission = null, address = '?', profileProofMatches = () => false, now = () => performance.now() }) {
    this.ws = ws;
    this.id = id;
    this.limits = limits;
    this.rooms = rooms;
    this.stats = stats;
    this.log = log;
    this.admission = admission;
    this.address = address;
    this.profileProofMatches = profileProofMatches;
    this.now = now;
    /** @type {import('./room.js').Room|null} */
    this.room = null;
    this.name = '';
    this.profileId = '';
    this.position = [0, 0, 0];
    this.heading = 0;
    this.expression = { emotion: 0, intensity: 0, aus: {} };
    this.look = DEFAULT_LOOK;
    this.muted = false;
    /** Interest management bookkeeping (see Room.relay). */
    this.lastFarStateMs = -Infinity;
    this.lastCrowdStateMs = -Infinity;
    this.mouthSeq = 0;
    /** Messages that must arrive (joins, leaves, expressions). @type {Uint8Array[]} */
    this.control = [];
    /** Messages a backlogged recipient may skip (state, mouth, audio). @type {Uint8Array[]} */
    this.stream = [];
    this.bucket = new TokenBucket(limits.maxMessagesPerSecond, limits.messageBurst, now);
    /** Expressions are relayed to the whole room: their own, lower rate. */
    this.expressionBucket = new TokenBucket(limits.maxExpressionsPerSecond, limits.expressionBurst, now);
    /** Presence changes and reactions go to the whole room as well. */
    this.presenceBucket = new TokenBucket(limits.maxPresencePerSecond, limits.presenceBurst, now);
    this.chatBucket = new TokenBucket(limits.maxChatsPerSecond, limits.chatBurst, now);
    this.closed = false;
    /** A JOIN is waiting for the cluster's answer (rooms.bridge.roomSettings); `waiting` holds what came after it. */
    this.joining = false;
    this.waiting = null;
    this.passcodeHash = null;
    /** The token that attaches this session's next media connection (see newMediaToken). */
    this.mediaToken = '';
    /** A ping went out and no pong has come back yet (server.js closes the connection at the next ping). */
    this.awaitingPong = false;
    /** The session this connection carries media for (after MEDIA_ATTACH), else null. */
    this.owner = null;
    /** This session's media connection, else null: AUDIO and MOUTH for this user go there. */
    this.media = null;
    this.joinTimer = setTimeout(() => this.fail('ERR_JOIN_TIMEOUT', `${limits.joinTimeoutMs} ms`), limits.joinTimeoutMs);
  }

  /** The user record others see. */
  record() {
    return { id: this.id, name: this.name, position: this.position, heading: this.heading, expression: this.expression, profileId: this.profileId, look: this.look, muted: this.muted };
  }

  /** @param {Uint8Array} msg */
  enqueueControl(msg) {
    if (this.closed) return;
    if (this.limits.bundleIntervalMs === 0) return this.sendNow(msg);
    this.control.push(msg);
  }

  /** @param {Uint8Array} msg */
  enqueueStream(msg) {
    if (this.closed) return;
    if (this.limits.bundleIntervalMs === 0) return this.sendNow(msg);
    this.stream.push(msg);
  }

  /** Unbundled mode (bundleIntervalMs = 0, for comparison benchmarks): one frame per message. */
  sendNow(msg) {
    if (this.closed) return;
    this.ws.send(encodeFrame([msg]), { binary: true });
    this.stats.framesOut++;
    this.stats.messagesOut++;
  }

  /**
   * Sends everything queued as one frame. Called every bundleIntervalMs.
   * @param {{serverOverBudget?: boolean}} [o] the server's outgoing total is over
   *   maxTotalBufferedBytes: no droppable traffic this time
   * @returns {number} messages delivered
   */
  flush({ serverOverBudget = false } = {}) {
    if (this.closed || (this.control.length === 0 && this.stream.length === 0)) return 0;
    const buffered = this.ws.bufferedAmount;
    if (buffered > this.limits.hardBufferedBytes) {
      this.fail('ERR_SLOW_CLIENT', `${buffered} bytes buffered, limit ${this.limits.hardBufferedBytes}`);
      return 0;
    }
    let messages = this.control;
    if (buffered > this.limits.softBufferedBytes || serverOverBudget) {
      this.stats.droppedStream += this.stream.length;
    } else if (this.stream.length) {
      messages = messages.length ? messages.concat(this.stream) : this.stream;
    }
    this.control = [];
    this.stream = [];
    if (messages.length === 0) return 0;
    this.ws.send(encodeFrame(messages), { binary: true });
    this.stats.framesOut++;
    this.stats.messagesOut += messages.length;
    return messages.length;
  }

  /**
   * Handles one WebSocket message from the client.
   * @param {Buffer} data
   * @param {boolean} isBinary
   */
  onFrame(data, isBinary) {
    if (this.closed) return;
    try {
      if (!isBinary) throw new ProtocolError('ERR_TEXT_FRAME');
      const messages = decodeFrame(data);
      if (!this.bucket.take(messages.length)) {
        throw new ProtocolError('ERR_RATE_LIMITED', `limit ${this.limits.maxMessagesPerSecond}/s, burst ${this.limits.messageBurst}`);
      }
      this.stats.messagesIn += messages.length;
      for (let i = 0; i < messages.length; i++) {
        if (this.joining) {
          // The JOIN waits for the cluster: what follows it waits too, in order (bounded).
          this.waiting ??= [];
          if (this.waiting.length + messages.length - i > this.limits.maxMessagesWhileJoining) {
            throw new ProtocolError('ERR_RATE_LIMITED', `more than ${this.limits.maxMessagesWhileJoining} messages while the JOIN waits for the cluster`);
          }
          this.waiting.push(...messages.slice(i));
          return;
        }
        this.onMessage(messages[i].type, messages[i].payload);
        if (this.closed) return;
      }
    } catch (err) {
      if (err instanceof ProtocolError) this.fail(err.code, err.detail);
      else {
        this.log(`session ${this.id}: internal error ${err.stack ?? err}`);
        this.fail('ERR_MALFORMED_FRAME', 'internal error while handling the frame');
      }
    }
  }

  onMessage(type, payload) {
    if (!CLIENT_TYPES.has(type)) {
      if (KNOWN_TYPES.has(type)) throw new ProtocolError('ERR_DIRECTION', `type 0x${type.toString(16)}`);
      throw new ProtocolError('ERR_UNKNOWN_TYPE', `type 0x${type.toString(16).padStart(2, '0')}`);
    }
    if (this.owner) {
      if (!MEDIA_TYPES.has(type)) throw new ProtocolError('ERR_DIRECTION', `type 0x${type.toString(16).padStart(2, '0')} on a media connection (AUDIO, MOUTH and PING only)`);
      if (type !== MsgType.PING) return this.owner.onMessage(type, payload);
    }
    if (type === MsgType.JOIN) return this.onJoin(payload);
    if (type === MsgType.MEDIA_ATTACH) return this.onMediaAttach(payload);
    if (type === MsgType.PING) {
      const t = decodePing(payload);
      this.ws.send(encodeFrame([encodeMessage(MsgType.PONG, encodePong(t, Date.now()))]), { binary: true });
      return;
    }
    if (!this.room) throw new ProtocolError('ERR_NOT_JOINED', `type 0x${type.toString(16).padStart(2, '0')}`);
    switch (type) {
      case MsgType.STATE: {
        const s = decodeState(payload);
        this.checkState(s);
        checkGaze(s.gaze, this.id);
        this.position = s.position;
        this.heading = s.heading;
        this.room.relay(MsgType.STATE, this, payload, this.now());
        return;
      }
      case MsgType.EXPRESSION: {
        if (!this.expressionBucket.take()) {
          throw new ProtocolError('ERR_RATE_LIMITED', `EXPRESSION limit ${this.limits.maxExpressionsPerSecond}/s, burst ${this.limits.expressionBurst}`);
        }
        const e = decodeExpression(payload); // at most MAX_EXPRESSION_AUS, each once
        this.expression = e;
        this.room.relay(MsgType.EXPRESSION, this, payload, this.now());
        return;
      }
      case MsgType.PRESENCE: {
        if (!this.presenceBucket.take()) {
          throw new ProtocolError('ERR_RATE_LIMITED', `PRESENCE and REACTION limit ${this.limits.maxPresencePerSecond}/s, burst ${this.limits.presenceBurst}`);
        }
        const p = decodePresence(payload);
        this.look = p.look;
        this.muted = p.muted;
        this.room.relay(MsgType.PRESENCE, this, payload, this.now());
        return;
      }
      case MsgType.REACTION:
        if (!this.presenceBucket.take()) {
          throw new ProtocolError('ERR_RATE_LIMITED', `PRESENCE and REACTION limit ${this.limits.maxPresencePerSecond}/s, burst ${this.limits.presenceBurst}`);
        }
        decodeReaction(payload);
        this.room.relay(MsgType.REACTION, this, payload, this.now());
        return;
      case MsgType.CHAT:
        if (!this.chatBucket.take()) {
          throw new ProtocolError('ERR_RATE_LIMITED', `CHAT limit ${this.limits.maxChatsPerSecond}/s, burst ${this.limits.chatBurst}`);
        }
        decodeChat(payload);
        this.room.relay(MsgType.CHAT, this, payload, this.now());
        return;
      case MsgType.MOUTH:
        decodeMouth(payload);
        this.room.relay(MsgType.MOUTH, this, payload, this.now());
        return;
      case MsgType.AUDIO:
        decodeAudio(payload);
        // Test switch (limits.testDropAudioFraction): lose some audio packets on purpose.
        if (this.limits.testDropAudioFraction > 0 && Math.random() < this.limits.testDropAudioFraction) {
          this.stats.audioDroppedByTest++;
          return;
        }
        this.room.relay(MsgType.AUDIO, this, payload, this.now());
        return;
      default:
        throw new ProtocolError('ERR_UNKNOWN_TYPE', `type 0x${type.toString(16)}`);
    }
  }

  checkState(s) {
    checkInWorld(s, this.limits.worldExtent);
  }

  onJoin(payload) {
    if (this.room || this.joining) throw new ProtocolError('ERR_ALREADY_JOINED');
    const j = decodeJoin(payload);
    if (!isValidRoomName(j.room, this.limits.maxRoomNameLength)) throw new ProtocolError('ERR_ROOM_INVALID', JSON.stringify(j.room).slice(0, 80));
    const name = normaliseName(j.name, this.limits.maxNameLength);
    if (name === null) throw new ProtocolError('ERR_NAME_INVALID', `max ${this.limits.maxNameLength} characters`);
    this.checkState(j);
    // Always-public rooms (the lobby): nobody may make them private (issue 16 item 9).
    if (j.passcode && this.limits.publicRooms.includes(j.room)) throw new ProtocolError('ERR_ROOM_PUBLIC', `room ${j.room}`);
    // Only its owner may wear a profile's face (issue 16 item 7: any profileId was taken verbatim).
    if (j.profileId && !this.profileProofMatches(j.profileId, j.profileProof)) {
      throw new ProtocolError('ERR_PROFILE_PROOF', `profile ${j.profileId.slice(0, 20)}: ${j.profileProof ? 'the proof does not match' : 'no proof'}`);
    }
    const held = this.rooms.resume(j.resumeToken, j.room);
    if (held) return this.completeJoin(j, name, held, undefined);
    const bridge = this.rooms.bridge;
    if (bridge && !this.rooms.rooms.get(j.room)?.members.size) {
      // First member of this room on this relay: whether the room exists elsewhere, and is private,
      // is the cluster's to say (issue 16 item 4). Messages that arrive meanwhile wait.
      this.joining = true;
      bridge.roomSettings(j.room).then(
        (settings) => this.afterClusterAnswer(() => this.completeJoin(j, name, null, settings)),
        (err) => this.afterClusterAnswer(() => { throw err; }),
      );
      return;
    }
    this.completeJoin(j, name, null, undefined);
  }

  /** Runs the rest of a JOIN once the cluster answered, then the messages that waited for it. */
  afterClusterAnswer(fn) {
    this.joining = false;
    if (this.closed) return;
    const waiting = this.waiting ?? [];
    this.waiting = null;
    this.handle(() => {
      fn();
      for (const { type, payload } of waiting) {
        if (this.closed) return;
        this.onMessage(type, payload);
      }
    });
  }

  /** Calls fn; a violation closes the connection with its code (as in onFrame). */
  handle(fn) {
    try {
      fn();
    } catch (err) {
      if (err instanceof ProtocolError) this.fail(err.code, err.detail);
      else {
        this.log(`session ${this.id}: internal error ${err.stack ?? err}`);
        this.fail('ERR_MALFORMED_FRAME', 'internal error while handling the frame');
      }
    }
  }

  /**
   * Admits a validated JOIN: resumes the held seat, or checks the room's passcode, back-off and
   * capacity and takes a new one.
   * @param {object} j the decoded JOIN
   * @param {string} name the normalised name
   * @param {ClientSession|null} held the seat this JOIN resumes
   * @param {{createdAtMs:number, passcodeHash:Uint8Array|null}|null|undefined} clusterSettings the
   *   cluster's settings of a room this relay did not hold (null: no relay holds it; undefined: no cluster
   *   question was asked)
   */
  completeJoin(j, name, held, clusterSettings) {
    const room = held ? held.room : this.rooms.getOrCreate(j.room);
    if (!held) {
      if (room.size === 0) {
        if (clusterSettings) room.adoptSettings(clusterSettings);
        else room.setPasscode(j.passcode);
      }
      if (room.passcodeHash && this.admission) {
        // Checked before the passcode is: a guess during the back-off is not even compared.
        const waitMs = this.admission.passcodeWaitMs(this.address, room.name);
        if (waitMs > 0) {
          this.rooms.releaseIfEmpty(room);
          throw new ProtocolError('ERR_PASSCODE_BACKOFF', `room ${room.name}: try again in ${Math.ceil(waitMs / 1000)} s`);
        }
      }
      if (!room.admits(j.passcode)) {
        this.admission?.passcodeFailed(this.address, room.name);
        this.rooms.releaseIfEmpty(room);
        throw new ProtocolError('ERR_PASSCODE', `room ${room.name}`);
      }
      if (room.size >= this.limits.maxUsersPerRoom) {
        this.rooms.releaseIfEmpty(room);
        throw new ProtocolError('ERR_ROOM_FULL', `${room.size} of ${this.limits.maxUsersPerRoom}`);
      }
    }
    clearTimeout(this.joinTimer);
    this.name = name;
    /** The hash of the passcode this member gave: checked again if the cluster's settings change. */
    this.passcodeHash = hashPasscode(j.passcode);
    this.profileId = j.profileId;
    this.position = j.position;
    this.heading = j.heading;
    this.expression = j.expression;
    this.look = j.look;
    this.muted = j.muted;
    this.room = room;
    if (held) {
      // Same seat: the id the others know, their view updated to where the user is now.
      this.id = held.id;
      this.resumeToken = held.resumeToken;
      this.passcodeHash = held.passcodeHash;
      room.takeOver(this, encodeState(j), encodeExpression(j.expression), encodePresence(j));
    } else {
      this.resumeToken = randomBytes(12).toString('base64url');
      room.add(this);
    }
    const mediaToken = this.newMediaToken();
    const welcome = encodeWelcome({
      selfId: this.id,
      serverTimeMs: Date.now(),
      bundleIntervalMs: this.limits.bundleIntervalMs,
      maxUsersPerRoom: this.limits.maxUsersPerRoom,
      hearingRadiusM: this.limits.hearingRadiusM,
      users: room.users(),
      resumeToken: this.resumeToken,
      mediaToken,
    });
    // The snapshot goes out at once, ahead of any bundled message that refers to it.
    this.ws.send(encodeFrame([encodeMessage(MsgType.WELCOME, welcome)]), { binary: true });
    this.log(`${held ? 'resume' : 'join'} room=${room.name} id=${this.id} name=${JSON.stringify(name)} users=${room.size} emotion=${EMOTIONS[j.expression.emotion] ?? j.expression.emotion}`);
  }

  /**
   * Gives this session a fresh media token, the only one that attaches a media connection to it
   * (the previous one is spent). Separate from the resume token (issue 16 item 12: the resume token
   * doubled as it and could be replayed from another address to take over a session's media).
   * @returns {string}
   */
  newMediaToken() {
    if (this.mediaToken && this.rooms.mediaTokens.get(this.mediaToken) === this) this.rooms.mediaTokens.delete(this.mediaToken);
    this.mediaToken = randomBytes(16).toString('base64url');
    this.rooms.mediaTokens.set(this.mediaToken, this);
    return this.mediaToken;
  }

  /**
   * Makes this connection the media connection of the joined session whose media token it names:
   * the token is spent, and MEDIA_READY carries the next one (for a re-attach after a lost media
   * connection). Only from the session's own address (IPv6: its /64). A second attach for the same
   * session replaces the first.
   */
  onMediaAttach(payload) {
    const token = decodeMediaAttach(payload);
    if (this.room || this.owner) throw new ProtocolError('ERR_MEDIA_TOKEN', 'this connection has already joined or attached');
    const owner = token ? this.rooms.mediaTokens.get(token) : null;
    if (!owner || owner.closed || !owner.room) throw new ProtocolError('ERR_MEDIA_TOKEN', 'no joined session has this media token (unknown, spent, or its session ended)');
    // Not spent by a try from elsewhere: the owner's own worker can still attach with it.
    if (addressKey(this.address) !== addressKey(owner.address)) throw new ProtocolError('ERR_MEDIA_TOKEN', 'the media token belongs to a session from another address');
    const next = owner.newMediaToken();
    clearTimeout(this.joinTimer);
    const previous = owner.media;
    this.owner = owner;
    this.id = owner.id;
    owner.media = this;
    if (previous) previous.closeMedia('replaced by a newer media connection');
    this.ws.send(encodeFrame([encodeMessage(MsgType.MEDIA_READY, encodeMediaReady(owner.id, next))]), { binary: true });
    this.log(`media attach room=${owner.room.name} id=${owner.id}`);
  }

  /** Ends a media connection normally (its session left, or a newer one attached). */
  closeMedia(reason) {
    if (this.closed) return;
    try {
      this.ws.close(1000, reason);
    } catch {
      this.ws.terminate();
    }
    this.leave();
  }

  /**
   * Reports a violation to the client (ERROR message, then close with the code's status) and
   * leaves the room. The room and every other member carry on.
   * @param {keyof typeof ErrorCode} code
   * @param {string} [detail]
   */
  fail(code, detail = '') {
    if (this.closed) return;
    this.stats.errors[code] = (this.stats.errors[code] ?? 0) + 1;
    this.log(`session ${this.id}: ${code}${detail ? ` (${detail})` : ''}`);
    try {
      if (code === 'ERR_SLOW_CLIENT') {
        // Only dropping the socket frees what is buffered for it: a close frame would wait behind
        // that backlog, and ws waits up to 30 s for the answer. The client sees 1006.
        this.ws.terminate();
      } else {
        if (this.ws.readyState === this.ws.OPEN) {
          this.ws.send(encodeFrame([encodeMessage(MsgType.ERROR, encodeError(code, detail))]), { binary: true });
        }
        this.ws.close(ErrorCode[code].status, code);
      }
    } catch (err) {
      this.log(`session ${this.id}: close failed: ${err.message}`);
      this.ws.terminate();
    }
    this.leave();
  }

  /**
   * Leaves the room (idempotent); called on close and on failure.
   * @param {{hold?:boolean}} [o] hold: the connection was lost without a close frame, so the seat is
   *   kept for resumeGraceMs and the others keep seeing the avatar meanwhile
   */
  leave({ hold = false } = {}) {
    if (this.closed) return;
    this.closed = true;
    clearTimeout(this.joinTimer);
    this.control = [];
    this.stream = [];
    if (this.owner) {
      if (this.owner.media === this) this.owner.media = null;
      this.owner = null;
      return;
    }
    if (this.rooms.mediaTokens.get(this.mediaToken) === this) this.rooms.mediaTokens.delete(this.mediaToken);
    this.media?.closeMedia('the session ended');
    this.media = null;
    if (this.room && hold && this.limits.resumeGraceMs > 0 && this.room.members.get(this.id) === this) {
      this.log(`hold room=${this.room.name} id=${this.id} for ${this.limits.resumeGraceMs} ms`);
      this.rooms.hold(this.resumeToken, this, this.limits.resumeGraceMs, () => {
        if (this.room?.members.get(this.id) === this) this.removeFromRoom();
      });
      return;
    }
    if (this.room && this.room.members.get(this.id) === this) this.removeFromRoom();
  }

  removeFromRoom() {
    if (this.room) {
      this.room.remove(this.id);
      this.rooms.releaseIfEmpty(this.room);
      this.log(`leave room=${this.room.name} id=${this.id} users=${this.room.size}`);
      this.room = null;
    }
  }
}
