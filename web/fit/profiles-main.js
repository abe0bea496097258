/**
 * /fit/profiles.html: the lobby picker (web/fit/lobby-picker.js) on a page of its own, so it is
 * usable and tested before the lobby mounts it, and the chosen face's VRM and glTF download
 * (web/fit/vrm-download.js, issue 21): a saved profile as the rooms draw it, or with no profile
 * chosen the standard face in the lobby's look; and "Use a VRM avatar" (web/fit/vrm-upload.js).
 * @module web/fit/profiles-main
 */
import { mountProfilePicker } from './lobby-picker.js';
import { mountVrmDownload, partsFromProfile, paintedParts, emotionSetFor, storedBalloonColour } from './vrm-download.js';
import { mountVrmUpload } from './vrm-upload.js';
import { chosenProfile } from './profile-client.js';
import { loadStandardFace } from '../render/face/face-fields.js';
import { normaliseLook, DEFAULT_LOOK } from '../../protocol/look.js';
import { STORAGE_KEYS, readStoredJson } from '../../protocol/storage-keys.js';

const status = document.getElementById('status');
let standardPromise = null;
mountVrmDownload(document.getElementById('vrm-host'), {
  getParts: async () => {
    standardPromise ??= loadStandardFace();
    const standard = await standardPromise;
    const id = chosenProfile();
    const storedLook = normaliseLook(readStoredJson(localStorage, STORAGE_KEYS.LOOK));
    if (!id) {
      const look = storedLook ?? DEFAULT_LOOK;
      const name = localStorage.getItem(STORAGE_KEYS.NAME)?.trim() || 'Me';
      return { parts: paintedParts(standard, look.faceStyle), name, emotionSet: emotionSetFor(standard), mouth: standard.mouth, balloonColour: look.balloonColor };
    }
    const { parts, profile } = await partsFromProfile(standard, id);
    const balloonColour = normaliseLook(profile.look)?.balloonColor ?? storedBalloonColour();
    return { parts, name: profile.name, emotionSet: emotionSetFor(standard, profile.expressions), mouth: standard.mouth, balloonColour };
  },
});
const upload = mountVrmUpload(document.getElementById('vrm-upload-host'));
mountProfilePicker(document.getElementById('profile-picker'), {
  onChange: (id, profile) => { upload.refresh(); status.textContent = id ? `Rooms will show your face "${profile.name}".` : 'Rooms will show the standard face.'; },
}).then(({ profiles }) => {
  status.textContent = profiles.length === 1 ? 'One face of yours is saved in this browser.' : `${profiles.length || 'No'} faces of yours are saved in this browser.`;
  document.body.dataset.ready = 'true';
}).catch((e) => {
  status.textContent = `Your saved faces could not be listed (${e.message}): reload the page to try again.`;
});
