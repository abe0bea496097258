/**
 * The people panel: everyone in the room (this user first) with their emotion, whether they are
 * speaking and whether they are muted; for each of the others a volume slider, "Mute for me" (for
 * this listener only) and "Go to"; the Leave button. A menu button (`toggleButton`) opens and
 * closes it. Rows are kept and updated in place, so that a slider being dragged is not rebuilt
 * under the pointer. Plain DOM; every user-supplied string goes through textContent.
 * @module web/ui/people-panel
 */
import { el } from './dom.js';
import { emotionIcon } from './emotion-bar.js';

/**
 * One person as the panel shows them.
 * @typedef {object} PersonRow
 * @property {number} id
 * @property {string} label the name, with a suffix where two people share it (web/world/people.js)
 * @property {boolean} self
 * @property {string} emotion
 * @property {boolean} muted that person muted their microphone
 * @property {boolean} speaking
 * @property {number} volume this listener's volume for them, 0..1
 * @property {boolean} mutedForMe
 */

/**
 * @param {object} o
 * @param {HTMLElement} o.root
 * @param {(id:number, volume:number) => void} o.onVolume volume 0..1
 * @param {(id:number, on:boolean) => void} o.onMuteForMe
 * @param {(id:number) => void} o.onGoTo
 * @param {() => void} o.onLeave
 * @param {(open:boolean) => void} [o.onToggle] after the panel opened or closed
 * @param {boolean} [o.open=true]
 */
export function createPeoplePanel({ root, onVolume, onMuteForMe, onGoTo, onLeave, onToggle = () => {}, open = true }) {
  const title = el('h2', { id: 'people-title', text: 'People here (1)' });
  const leave = el('button', { type: 'button', class: 'leave', id: 'leave-room', text: 'Leave', title: 'Leave the room and go back to the lobby', onclick: () => onLeave() });
  const list = el('ul', { class: 'people-list', 'aria-labelledby': 'people-title' });
  const panel = el('aside', { class: 'people-panel', id: 'people', 'aria-labelledby': 'people-title' },
    el('div', { class: 'people-head' }, title, leave), list);
  const toggleButton = el('button', { type: 'button', role: 'menuitemcheckbox', 'aria-checked': 'false', 'aria-controls': 'people', id: 'toggle-people', text: 'People (1)', onclick: () => toggle() });
  root.append(panel);
  /** @type {Map<number, {li: HTMLElement, row: PersonRow, parts: object}>} */
  const rows = new Map();
  toggle(open);

  function toggle(show = panel.hidden) {
    panel.hidden = !show;
    toggleButton.setAttribute('aria-checked', String(show));
    onToggle(show);
    return show;
  }

  function makeRow(row) {
    const name = el('span', { class: 'person-name' });
    const emotion = el('span', { class: 'person-emotion' });
    const muted = el('span', { class: 'person-muted', title: 'Microphone off', text: 'muted' });
    const speaking = el('span', { class: 'person-speaking', text: 'speaking' });
    const dot = el('span', { class: 'speaking-dot', 'aria-hidden': 'true' });
    const li = el('li', { class: 'person', 'data-id': String(row.id) },
      el('div', { class: 'person-line' }, dot, name, el('span', { class: 'person-status' }, emotion, muted, speaking)));
    const parts = { name, emotion, muted, speaking, dot };
    if (!row.self) {
      const volume = el('input', { type: 'range', class: 'person-volume', min: '0', max: '100', step: '5', value: '100' });
      const volumeText = el('span', { class: 'person-volume-text', 'aria-hidden': 'true' });
      const muteForMe = el('button', { type: 'button', class: 'mute-for-me', 'aria-pressed': 'false', text: 'Mute for me' });
      const goTo = el('button', { type: 'button', class: 'go-to', text: 'Go to' });
      volume.addEventListener('input', () => {
        volumeText.textContent = `${volume.value} %`;
        onVolume(row.id, Number(volume.value) / 100);
      });
      muteForMe.addEventListener('click', () => onMuteForMe(row.id, muteForMe.getAttribute('aria-pressed') !== 'true'));
      goTo.addEventListener('click', () => onGoTo(row.id));
      li.append(el('div', { class: 'person-controls' }, el('label', { class: 'person-volume-label', title: 'Your volume for them' }, el('span', { class: 'person-volume-icon', 'aria-hidden': 'true', text: '🔈' }), volume, volumeText), muteForMe, goTo));
      Object.assign(parts, { volume, volumeText, muteForMe, goTo });
    }
    return { li, row: null, parts };
  }

  function fill(entry, row) {
    const { parts, li } = entry;
    const was = entry.row;
    entry.row = { ...row };
    if (was?.label !== row.label) {
      parts.name.textContent = row.self ? `${row.label} (you)` : row.label;
      if (parts.volume) {
        parts.volume.setAttribute('aria-label', `Volume for ${row.label}`);
        parts.muteForMe.setAttribute('aria-label', `Mute ${row.label} for me`);
        parts.goTo.setAttribute('aria-label', `Go to ${row.label}`);
      }
    }
    if (was?.emotion !== row.emotion) parts.emotion.textContent = `${emotionIcon(row.emotion)} ${row.emotion}`;
    parts.muted.hidden = !row.muted;
    li.classList.toggle('is-muted', row.muted);
    setSpeakingParts(entry, row.speaking);
    if (parts.volume) {
      const v = String(Math.round(row.volume * 100));
      if (parts.volume.value !== v && document.activeElement !== parts.volume) parts.volume.value = v;
      parts.volumeText.textContent = `${parts.volume.value} %`;
      parts.muteForMe.setAttribute('aria-pressed', String(row.mutedForMe));
      parts.muteForMe.textContent = row.mutedForMe ? 'Unmute for me' : 'Mute for me';
      li.classList.toggle('is-muted-for-me', row.mutedForMe);
    }
  }

  function setSpeakingParts(entry, on) {
    entry.row.speaking = on;
    entry.parts.speaking.hidden = !on;
    entry.li.classList.toggle('is-speaking', on);
  }

  return {
    element: panel,
    toggleButton,
    leaveButton: leave,
    toggle,
    get open() { return !panel.hidden; },
    /**
     * Shows exactly these people, in this order.
     * @param {PersonRow[]} people
     */
    setPeople(people) {
      title.textContent = `People here (${people.length})`;
      toggleButton.textContent = `People (${people.length})`;
      const keep = new Set(people.map((p) => p.id));
      for (const [id, entry] of rows) {
        if (!keep.has(id) || entry.row.self !== people.find((p) => p.id === id).self) {
          entry.li.remove();
          rows.delete(id);
        }
      }
      people.forEach((p, i) => {
        let entry = rows.get(p.id);
        if (!entry) {
          entry = makeRow(p);
          rows.set(p.id, entry);
        }
        fill(entry, p);
        if (list.children[i] !== entry.li) list.insertBefore(entry.li, list.children[i] ?? null);
      });
    },
    /** @param {number} id @param {boolean} on */
    setSpeaking(id, on) {
      const entry = rows.get(id);
      if (entry && entry.row.speaking !== on) setSpeakingParts(entry, on);
    },
    /** What the panel shows now, for the test API (state().people). @returns {PersonRow[]} */
    shown() {
      return [...list.children].map((li) => ({ ...rows.get(Number(li.dataset.id)).row }));
    },
  };
}
