/**
 * The lobby's look picker: balloon colour (the lobby's swatches or any colour) and face style,
 * with a live preview of the avatar (web/render/face/look-preview.js). Every change is kept at
 * once (web/app/look-choice.js), so the room draws exactly what was picked, after any reload.
 * @module web/app/lobby-look
 */
import { BALLOON_COLOURS, FACE_STYLES, normaliseLook } from '../../protocol/look.js';
import { loadLook, saveLook } from './look-choice.js';
import { el } from '../ui/dom.js';

/** What the lobby calls each face style, in FACE_STYLES order. */
export const FACE_STYLE_NAMES = Object.freeze({ neutral: 'Natural', cartoon: 'Cartoon', 'cartoon-blue': 'Blue', 'cartoon-clown': 'Clown' });
const COLOUR_NAMES = ['coral', 'orange', 'yellow', 'green', 'teal', 'sky blue', 'indigo', 'violet', 'pink', 'grey'];

/**
 * Mounts the picker into `host`.
 * @param {HTMLElement} host
 * @param {Storage|null} storage
 * @returns {{look: () => import('../../protocol/look.js').Look, set: (look: unknown) => boolean, preview: Promise<object|null>}}
 *   set: takes a look from elsewhere (a chosen profile's); false, and nothing changes, when it is not one
 */
export function mountLookPicker(host, storage) {
  let look = loadLook(storage);
  const previewHost = el('div', { class: 'look-preview', id: 'look-preview', role: 'img', 'aria-label': 'Preview of your avatar' });
  const swatches = BALLOON_COLOURS.map((c, i) => el('button', {
    type: 'button', class: 'swatch', role: 'radio', 'data-colour': c, 'aria-label': `Balloon colour: ${COLOUR_NAMES[i]}`, title: COLOUR_NAMES[i], style: `background:${c}`,
    onclick: () => set({ ...look, balloonColor: c }),
  }));
  const custom = el('input', { type: 'color', id: 'look-colour', 'aria-label': 'Any balloon colour', title: 'Any colour', value: look.balloonColor });
  custom.addEventListener('input', () => set({ ...look, balloonColor: custom.value }));
  const styles = FACE_STYLES.map((s) => el('button', {
    type: 'button', class: 'style', role: 'radio', 'data-style': s, text: FACE_STYLE_NAMES[s],
    onclick: () => set({ ...look, faceStyle: s }),
  }));
  host.append(el('fieldset', { class: 'look', id: 'look' },
    el('legend', { text: 'Your look' }),
    previewHost,
    el('div', { class: 'look-choices' },
      el('div', { class: 'swatches', role: 'radiogroup', 'aria-label': 'Balloon colour' }, ...swatches, custom),
      el('div', { class: 'styles', role: 'radiogroup', 'aria-label': 'Face style' }, ...styles))));

  let preview = null;
  const previewReady = import('../render/face/look-preview.js')
    .then(({ createLookPreview }) => createLookPreview(previewHost, look))
    .then((p) => { preview = p; p.set(look); return p; })
    .catch((err) => {
      console.warn(`look preview unavailable: ${err.message}`);
      previewHost.replaceChildren(el('p', { class: 'look-preview-off', text: 'The preview cannot be shown in this browser; your choice is kept all the same.' }));
      return null;
    });

  function mark() {
    for (const b of swatches) b.setAttribute('aria-checked', String(b.dataset.colour === look.balloonColor));
    for (const b of styles) b.setAttribute('aria-checked', String(b.dataset.style === look.faceStyle));
    custom.value = look.balloonColor;
  }
  function set(next) {
    look = next;
    saveLook(storage, look);
    mark();
    preview?.set(look);
  }
  mark();
  return {
    look: () => ({ ...look }),
    set: (v) => {
      const l = normaliseLook(v);
      if (l) set(l);
      return Boolean(l);
    },
    preview: previewReady,
  };
}
