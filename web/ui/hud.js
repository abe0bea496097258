/**
 * The on-screen chrome of the room page: menu bar (view mode, help, room link), help panel (keys,
 * mode, the room's link) and the connection banner. The people present have their own panel
 * (web/ui/people-panel.js), whose menu button goes into this menu bar (addMenuItem). On a narrow
 * window the bar folds its items behind a Menu button, the microphone button staying on the bar
 * (web/ui/compact-menu.js). Plain DOM; every user-supplied string goes through textContent, never
 * innerHTML.
 */
import { el } from './dom.js';
import { createCompactMenu } from './compact-menu.js';
import { WIDE_MIN_PX } from './hud-layout.js';
import { statusText } from './room-problems.js';

const EMOTION_HELP = [
  ['F1 / 1', 'anger'], ['F2 / 2', 'sadness'], ['F3 / 3', 'happiness'], ['F4 / 4', 'disgust'],
  ['F5 / 5', 'surprise'], ['F6 / 6', 'fear'], ['F7 / 0', 'neutral'],
];


/**
 * @param {object} opts
 * @param {HTMLElement} opts.root container laid over the canvas
 * @param {string} opts.room
 * @param {string} opts.roomLink shareable URL
 * @param {(mode:'walk'|'fly') => void} opts.onMode
 * @param {(on:boolean) => void} [opts.onSelfView] the self-view (mirror of your face) toggled
 * @param {boolean} [opts.touch=false] a touch screen: the help explains the joystick and fingers
 */
export function createHud({ root, room, roomLink, onMode, onSelfView = () => {}, touch = false }) {
  const walkButton = el('button', { type: 'button', role: 'menuitemradio', 'aria-checked': 'true', id: 'mode-walk', text: 'Walk Mode', onclick: () => onMode('walk') });
  const flyButton = el('button', { type: 'button', role: 'menuitemradio', 'aria-checked': 'false', id: 'mode-fly', text: 'Fly Mode', onclick: () => onMode('fly') });
  const helpButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'true', id: 'toggle-help', text: 'Help', onclick: () => toggleHelp() });
  // The microphone button shows its state at a glance: a crossed-out microphone on red while
  // muted, the level the others hear along its bottom edge, green with "Live" while push-to-talk
  // is held (showMicLevel).
  const muteText = el('span', { class: 'mute-text', text: 'Mute' });
  const muteButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'false', id: 'toggle-mute', class: 'mute-button' },
    el('span', { class: 'mic-icon', 'aria-hidden': 'true', text: '🎤' }), muteText, keyHint('M'),
    el('span', { class: 'mic-level', 'aria-hidden': 'true' }));
  /** What the microphone button shows now (showMicLevel), for setVoice and the test API. */
  const micShown = { level: 0, live: false, muted: false };
  const pttButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'false', id: 'toggle-ptt' }, 'Push-to-talk', keyHint('V'));
  const enableAudio = el('button', { type: 'button', class: 'enable-audio', id: 'enable-audio', text: 'Click to enable audio', hidden: '' });
  const voiceSetupButton = el('button', { type: 'button', role: 'menuitem', id: 'voice-setup', text: 'Voice setup' });
  const scopeButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'false', id: 'toggle-scope', text: 'Scope' });
  const selfViewButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'true', id: 'toggle-self-view', onclick: () => toggleSelfView() }, 'Self-view', keyHint('C'));
  let voiceHandlers = null;
  voiceSetupButton.addEventListener('click', () => voiceHandlers?.onVoiceSetup());
  scopeButton.addEventListener('click', () => scopeButton.setAttribute('aria-checked', String(Boolean(voiceHandlers?.onScope()))));
  // With push-to-talk on, the microphone button is held to talk (a phone has no V key): pressing
  // it talks until it is let go, and that press is not also a click on Mute.
  let heldToTalk = false;
  muteButton.addEventListener('pointerdown', (ev) => {
    if (!voiceHandlers?.pushToTalk || !voiceHandlers.onTalk) return;
    heldToTalk = true;
    muteButton.setPointerCapture?.(ev.pointerId);
    voiceHandlers.onTalk(true);
  });
  const letGo = () => {
    if (!heldToTalk) return;
    voiceHandlers?.onTalk?.(false);
    // The click that ends this press comes next: it must not toggle Mute.
    setTimeout(() => { heldToTalk = false; }, 0);
  };
  for (const type of ['pointerup', 'pointercancel', 'lostpointercapture']) muteButton.addEventListener(type, letGo);
  muteButton.addEventListener('click', () => {
    if (heldToTalk || voiceHandlers?.pushToTalk) return;
    voiceHandlers?.onMute(muteButton.getAttribute('aria-checked') !== 'true');
  });
  pttButton.addEventListener('click', () => voiceHandlers?.onPushToTalk(pttButton.getAttribute('aria-checked') !== 'true'));
  enableAudio.addEventListener('click', () => voiceHandlers?.onEnableAudio());
  const copyButton = el('button', { type: 'button', role: 'menuitem', id: 'copy-link', text: 'Copy room link', onclick: () => copyLink() });
  const roomLabel = el('span', { class: 'room-name', text: `Room: ${room}` });
  const items = el('div', { class: 'menu-items', id: 'menu-items' },
    el('span', { class: 'menu-group', role: 'group', 'aria-label': 'View mode' }, walkButton, flyButton),
    muteButton, pttButton, voiceSetupButton, scopeButton, selfViewButton, helpButton, copyButton);
  const menu = el('nav', { class: 'menubar', role: 'menubar', 'aria-label': 'View' },
    el('span', { class: 'brand', text: 'Cyberspace' }), roomLabel, items);

  const modeLine = el('p', { class: 'mode-line', text: 'Walk Mode: you see through your avatar\'s eyes.' });
  const link = el('a', { href: roomLink, class: 'room-link', text: roomLink });
  const keys = el('dl', { class: 'keys' },
    el('dt', { text: 'W S / ↑ ↓' }), el('dd', { text: 'forward, back' }),
    el('dt', { text: 'A D / ← →' }), el('dd', { text: 'turn left, right' }),
    el('dt', { text: 'drag' }), el('dd', { text: 'Walk: move and turn · Fly: orbit, wheel: zoom' }),
    el('dt', { text: 'M / hold V' }), el('dd', { text: 'mute, push-to-talk' }),
    el('dt', { text: 'C' }), el('dd', { text: 'self-view: your own face, as in a mirror' }),
    el('dt', { text: 'F1-F7 / 1-6, 0' }), el('dd', { text: `${EMOTION_HELP.map(([k, e]) => `${k.split(' ')[0]} ${e}`).join(' · ')}, or the emotion buttons` }));
  if (touch) {
    keys.prepend(
      el('dt', { text: 'joystick' }), el('dd', { text: 'push up to walk, down to walk back, sideways to turn' }),
      el('dt', { text: 'one finger' }), el('dd', { text: 'drag to look around (Fly Mode: to circle round)' }),
      el('dt', { text: 'two fingers' }), el('dd', { text: 'pinch to zoom in Fly Mode' }));
  }
  const closeHelp = el('button', { type: 'button', class: 'help-close', text: 'Close', title: 'Close the help (the Help button brings it back)', onclick: () => toggleHelp(false) });
  const help = el('aside', { class: 'help', id: 'help', 'aria-label': 'Help' },
    el('div', { class: 'help-head' }, el('h2', { text: 'Help' }), closeHelp), keys, modeLine, el('p', { class: 'share' }, 'Share: ', link));

  const banner = el('div', { class: 'banner', role: 'status', 'aria-live': 'polite', hidden: '' });
  // What went wrong with the microphone, in plain words, and a Retry where trying again can help.
  const micNoticeText = el('span', { class: 'mic-notice-text' });
  const micRetry = el('button', { type: 'button', class: 'mic-retry', id: 'mic-retry', text: 'Retry', hidden: '', onclick: () => voiceHandlers?.onRetry?.() });
  const micNotice = el('div', { class: 'mic-notice', id: 'mic-notice', role: 'alert', hidden: '' }, micNoticeText, micRetry);
  // A small note while the room is drawn below the page's resolution (showResolution).
  const renderNote = el('p', { class: 'render-note', id: 'render-note', role: 'status', hidden: '' });
  let renderNotePercent = 100;
  root.append(menu, help, banner, micNotice, enableAudio, renderNote);
  const compact = createCompactMenu({ root, bar: menu, items, pinned: muteButton });
  // On a small or narrow window the help starts folded away (the Help button brings it back): on
  // a phone it would cover the scene, the chat and the emotion buttons.
  if (window.innerHeight < 560 || window.innerWidth < WIDE_MIN_PX) toggleHelp(false);

  function toggleHelp(show = help.hidden) {
    help.hidden = !show;
    helpButton.setAttribute('aria-checked', String(show));
    root.dispatchEvent(new Event('hudlayout'));
  }

  function showMuteText() {
    muteText.textContent = micShown.live ? 'Live' : micShown.muted ? 'Unmute' : 'Mute';
    muteButton.title = micShown.live ? 'Live: the others hear you while you hold V' : micShown.muted ? 'Unmute: let the others hear you' : 'Mute: the others stop hearing you';
  }

  function toggleSelfView(show = selfViewButton.getAttribute('aria-checked') !== 'true') {
    selfViewButton.setAttribute('aria-checked', String(show));
    onSelfView(show);
  }

  async function copyLink() {
    try {
      await navigator.clipboard.writeText(roomLink);
      copyButton.textContent = 'Link copied';
    } catch {
      copyButton.textContent = 'Copy failed: use the link in Help';
    }
    setTimeout(() => { copyButton.textContent = 'Copy room link'; }, 2000);
  }

  return {
    /** @param {'walk'|'fly'} mode */
    setMode(mode) {
      walkButton.setAttribute('aria-checked', String(mode === 'walk'));
      flyButton.setAttribute('aria-checked', String(mode === 'fly'));
      modeLine.textContent = mode === 'walk'
        ? 'Walk Mode: you see through your avatar\'s eyes.'
        : 'Fly Mode: a bird\'s-eye view; drag to orbit, wheel to zoom.';
    },
    /**
     * Puts a button into the menu bar, before Help.
     * @param {HTMLElement} button
     */
    addMenuItem(button) {
      items.insertBefore(button, helpButton);
    },
    /** The narrow window's Menu button and its list (web/ui/compact-menu.js). */
    compactMenu: compact,
    /** @param {{connected:boolean, reconnectInMs:number, error:string|null, code?:string|null}} s */
    setStatus(s) {
      if (s.connected) {
        banner.hidden = true;
        banner.className = 'banner';
        return;
      }
      banner.hidden = false;
      banner.className = 'banner banner-error';
      // Plain words (web/ui/room-problems.js); the relay's own message stays in the tooltip and the
      // console.
      banner.textContent = statusText(s);
      banner.title = s.error ?? '';
      if (s.error) console.info(`connection: ${s.code ?? ''} ${s.error}`);
    },
    /**
     * @param {{available:boolean, micReady?:boolean, muted?:boolean, pushToTalk?:boolean, needsGesture?:boolean, error?:string|null,
     *   onMute?:Function, onPushToTalk?:Function, onTalk?:(down:boolean)=>void, onEnableAudio?:Function, onRetry?:Function}} v
     *   onTalk: the microphone button held (down) or let go while push-to-talk is on
     *   micReady false (no working microphone) hides Mute, Push-to-talk, Voice setup and Scope;
     *   error is shown as it is, with a Retry button when onRetry is given
     */
    setVoice(v) {
      voiceHandlers = v.available ? v : null;
      muteButton.hidden = pttButton.hidden = voiceSetupButton.hidden = scopeButton.hidden = !v.available || v.micReady === false;
      muteButton.setAttribute('aria-checked', String(Boolean(v.muted)));
      micShown.muted = Boolean(v.muted);
      showMuteText();
      pttButton.setAttribute('aria-checked', String(Boolean(v.pushToTalk)));
      muteButton.title = v.pushToTalk ? 'Hold to talk (or hold V)' : '';
      enableAudio.hidden = !v.needsGesture;
      micNotice.hidden = !v.error;
      micNoticeText.textContent = v.error ?? '';
      micRetry.hidden = !v.error || !v.onRetry;
    },
    /**
     * Says (a small note) that the room is drawn below the page's resolution, and how far: the
     * resolution governor's scale (web/render/resolution-governor.js); hidden at 1. It stands just
     * below the self-view, right-aligned with it (or where the self-view would be). Cheap to call
     * every frame (the page changes only when what is shown does).
     * @param {number} scale 0..1 of the page's width and height
     * @param {{x:number, y:number, width:number, height:number}|null} [selfView] the self-view's
     *   place on the canvas (CSS px), null while it is hidden
     */
    showResolution(scale, selfView = null) {
      const percent = Math.round(Math.min(1, Math.max(0, scale)) * 100);
      // Under a small self-view (a phone) the short words, which stay within its width and so clear
      // of the notice beside it.
      const text = selfView && selfView.width < 160 ? `Resolution ${percent} %` : `Resolution lowered to ${percent} %`;
      if (percent !== renderNotePercent || text !== renderNote.textContent) {
        renderNotePercent = percent;
        renderNote.hidden = percent >= 100;
        renderNote.textContent = text;
        renderNote.title = 'This computer cannot draw the room at full resolution fast enough, so it is drawn with fewer pixels; the resolution goes back up when there is time to spare.';
      }
      const right = selfView ? `${Math.max(0, window.innerWidth - selfView.x - selfView.width)}px` : '12px';
      const top = selfView ? `${selfView.y + selfView.height + 6}px` : '52px';
      if (renderNote.style.right !== right) renderNote.style.right = right;
      if (renderNote.style.top !== top) renderNote.style.top = top;
    },
    /**
     * Shows on the microphone button the level the others hear and whether push-to-talk is live;
     * cheap to call every frame (the page changes only when what is shown does).
     * @param {{level:number, live:boolean}} m level 0..1 (0 while muted, with push-to-talk
     *   released or without a microphone); live: push-to-talk is held, the others hear you
     */
    showMicLevel({ level, live }) {
      const shown = Math.round(Math.max(0, Math.min(1, level)) * 100) / 100;
      if (shown !== micShown.level) {
        micShown.level = shown;
        muteButton.style.setProperty('--mic-level', String(shown));
      }
      if (Boolean(live) !== micShown.live) {
        micShown.live = Boolean(live);
        muteButton.classList.toggle('is-live', micShown.live);
        showMuteText();
      }
    },
    /** @returns {{level:number, live:boolean}} what the microphone button shows (docs/testing.md) */
    muteButtonShown: () => ({ level: micShown.level, live: micShown.live }),
    toggleHelp,
    toggleSelfView,
  };
}

/** The key of a menu item, shown after its name where there is a keyboard (not on a narrow window). */
function keyHint(key) {
  return el('span', { class: 'key-hint', text: ` (${key})` });
}
