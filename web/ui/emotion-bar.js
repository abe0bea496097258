/**
 * The emotion bar: one real button per emotion (the six, neutral, then the user's own from the AU
 * editor), usable by mouse, touch and keyboard (Tab, then Enter or Space); the one shown now has
 * aria-pressed="true". The keys stay (F1-F7, 1-6 and 0, F8-F12: web/input/controls.js); both end in
 * the same function (web/app/room-input.js chooseEmotion). Plain DOM; names go through textContent.
 * @module web/ui/emotion-bar
 */
import { el } from './dom.js';

/** A face for each standard emotion (drawn in the page's emoji font). */
export const EMOTION_ICONS = Object.freeze({
  anger: '😠', sadness: '😢', happiness: '😊', disgust: '🤢', surprise: '😮', fear: '😨', neutral: '😐',
});

/** The standard emotions in function-key order, and their keys. */
export const STANDARD_CHOICES = Object.freeze([
  ['anger', 'F1', '1'], ['sadness', 'F2', '2'], ['happiness', 'F3', '3'], ['disgust', 'F4', '4'],
  ['surprise', 'F5', '5'], ['fear', 'F6', '6'], ['neutral', 'F7', '0'],
].map(([name, fkey, digit]) => Object.freeze({ name, keys: [fkey, digit] })));

/** The icon of an emotion: its face, or a sparkle for the user's own. @param {string} name */
export function emotionIcon(name) {
  return EMOTION_ICONS[name] ?? '✨';
}

/**
 * The bar's buttons for an emotion set: the standard ones (with the keys the user's set binds, when
 * it moved them), then the user's own emotions (web/world/emotion-set.js: names that are not
 * standard), each with its key if it has one.
 * @param {{emotions: Record<string, {key: string|null}>}|null} set
 * @returns {{name: string, keys: string[], custom: boolean}[]}
 */
export function emotionChoices(set) {
  const emotions = set?.emotions ?? {};
  const bound = (name, fallback) => {
    const key = emotions[name]?.key;
    return key === undefined ? fallback : [key, fallback[1]].filter(Boolean);
  };
  const standard = STANDARD_CHOICES.map((c) => ({ name: c.name, keys: c.name === 'neutral' ? c.keys.slice() : bound(c.name, c.keys), custom: false }));
  const own = Object.entries(emotions)
    .filter(([name]) => !(name in EMOTION_ICONS))
    .map(([name, d]) => ({ name, keys: d.key ? [d.key] : [], custom: true }));
  return [...standard, ...own];
}

/**
 * @param {object} o
 * @param {HTMLElement} o.root
 * @param {(name: string) => void} o.onChoose the emotion's name in the user's set ('neutral',
 *   'anger', …, or an own emotion's name)
 */
export function createEmotionBar({ root, onChoose }) {
  const bar = el('div', { class: 'emotion-bar', id: 'emotion-bar', role: 'group', 'aria-label': 'Emotions' });
  root.append(bar);
  let current = 'neutral';
  // Where the faces come from the page's web font, set them again once it has loaded (as the
  // reaction buttons do, web/ui/chat-panel.js).
  document.fonts?.load?.("18px 'Noto Emoji'", Object.values(EMOTION_ICONS).join('') + '✨').then(() => {
    for (const icon of bar.querySelectorAll('.emotion-icon')) icon.textContent = icon.dataset.icon;
  }).catch(() => {});

  const api = {
    element: bar,
    /** @param {{name: string, keys: string[], custom: boolean}[]} choices */
    setChoices(choices) {
      bar.replaceChildren(...choices.map((c) => {
        const icon = emotionIcon(c.name);
        const keys = c.keys.length ? ` (${c.keys.join(' or ')})` : '';
        return el('button', {
          type: 'button', class: `emotion${c.custom ? ' emotion-custom' : ''}`, 'data-emotion': c.name,
          'aria-pressed': String(c.name === current), title: `${c.name}${keys}`,
          ...(c.keys.length ? { 'aria-keyshortcuts': c.keys.join(' ') } : {}),
          onclick: () => onChoose(c.name),
        }, el('span', { class: 'emotion-icon', 'aria-hidden': 'true', 'data-icon': icon, text: icon }), el('span', { class: 'emotion-name', text: c.name }));
      }));
    },
    /** Marks the emotion shown now (its name in the user's set). @param {string} name */
    setCurrent(name) {
      current = name;
      for (const b of bar.children) b.setAttribute('aria-pressed', String(b.dataset.emotion === name));
    },
    get current() { return current; },
  };
  api.setChoices(emotionChoices(null));
  return api;
}
