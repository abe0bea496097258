/**
 * Scoring on the MBROLA voices (bench/voice/mbrola.js: real speakers' diphones, exact phone
 * labels): per voice, per vowel, confusion, silence, bilabial closure, for our speaker model
 * (enrolled and not), the paper's network (enrolled and not) and the nearest-centroid baseline,
 * all on the same files. Used by `npm run eval:lipsync` (bench/voice/eval.js).
 *
 * Rules (fixed before any scoring): a frame whose centre lies in a vowel more than 20 ms from
 * both of its phone boundaries is scored as that vowel; one whose whole window lies in a pause,
 * 20 ms clear of it, must be closed; consonant frames are not scored. A bilabial (m b p) counts
 * as closed when, for at least one frame centred inside it, the mouth is closed or nearly
 * closed: `vowel` closed, or the inner lips at most {@link NEAR_CLOSED_MM} apart.
 * @module bench/voice/eval-mbrola
 */
import { analyse } from '../../tools/lipsync/speaker-model.js';
import { segmentEnrolment } from '../../tools/lipsync/speaker-enrol.js';
import { createCore, loadKeyShapes, loadMouthIndex } from '../../tools/lipsync/analysis.js';
import { ENROLLED_MEAN_WEIGHT, FINETUNE_STEPS_DEFAULT, VOWELS } from '../../protocol/voice-constants.js';
import { SCORE_OUTPUTS, emptyScore, scoreItem } from './mbrola.js';

/** Inner-lip gap (mm) at or under which a mouth counts as nearly closed: under half the smallest vowel's (i, u: 4 mm). */
export const NEAR_CLOSED_MM = 1.5;
const V5 = VOWELS.slice(0, 5);

/** Enrols with the core (either model) from one recording; returns the profile or the error. */
function enrolProfile(it, model) {
  const core = createCore(it.rateHz, { model });
  try {
    core.enrollBegin(-2);
    core.push(it.enroll);
    core.enrollBegin(-1);
    core.enrollFinish(model === 'paper' ? FINETUNE_STEPS_DEFAULT : 0);
    return { profile: core.exportActive() };
  } catch (e) {
    return { error: e.errorName ?? e.message };
  } finally {
    core.destroy();
  }
}

function runCore(it, { model, profile }) {
  const core = createCore(it.rateHz, { model, weights: profile });
  try {
    if (profile && model === 'paper') core.setMeanWeight(ENROLLED_MEAN_WEIGHT);
    return core.push(it.test).map((f) => ({ t: f.t, vowel: f.vowel, mouth: f.mouth }));
  } finally {
    core.destroy();
  }
}

/** The baseline: the five enrolment vowels' mean cepstra as templates, nearest wins; gate below 0.5 is closed. */
function runCentroid(it, keys) {
  const cents = segmentEnrolment(analyse(it.enroll, it.rateHz)).map((fs) => {
    const m = new Float64Array(20);
    for (const c of fs) for (let i = 0; i < 20; i++) m[i] += c[i] / fs.length;
    return m;
  });
  return analyse(it.test, it.rateHz).map((f) => {
    let best = 5;
    if (f.gate >= 0.5) {
      let bd = Infinity;
      cents.forEach((c, v) => {
        let d = 0;
        for (let i = 0; i < 20; i++) d += (f.cep[i] - c[i]) ** 2;
        if (d < bd) { bd = d; best = v; }
      });
    }
    return { t: f.t, vowel: VOWELS[best], mouth: keys[best] };
  });
}

/** Systems compared, in table order. */
export const SYSTEMS = Object.freeze([
  { key: 'speaker', title: 'speaker model, enrolled (default)', enrolled: true, run: (it, p) => runCore(it, { model: 'speaker', profile: p.speaker }) },
  { key: 'speakerNone', title: 'speaker model, no enrolment', enrolled: false, run: (it) => runCore(it, { model: 'speaker' }) },
  { key: 'paper', title: `paper 20-20-13, enrolled (select + ${FINETUNE_STEPS_DEFAULT} fine-tune steps)`, enrolled: true, run: (it, p) => runCore(it, { model: 'paper', profile: p.paper }) },
  { key: 'paperNone', title: 'paper 20-20-13, generic set', enrolled: false, run: (it) => runCore(it, { model: 'paper' }) },
  { key: 'centroid', title: 'nearest centroid of the enrolment cepstra (baseline)', enrolled: true, run: (it, p, keys) => runCentroid(it, keys) },
]);

/**
 * Our bilabial rule: a frame shows the lips closed when `vowel` is closed or the inner lips are at
 * most {@link NEAR_CLOSED_MM} apart.
 * @param {ReturnType<typeof loadMouthIndex>} [ix]
 */
export function nearClosed(ix = loadMouthIndex()) {
  return (f) => f.vowel === 'closed' || Math.abs(f.mouth[ix.lower_inner_y] - f.mouth[ix.upper_inner_y]) <= NEAR_CLOSED_MM;
}

/**
 * Scores one system's frames on one item (mbrola.js `scoreItem` with {@link nearClosed}).
 * @param {{t:number, vowel:string, mouth:ArrayLike<number>}[]} frames
 * @param {{phones:object[], rateHz:number}} it
 */
export function scoreFrames(frames, it, ix = loadMouthIndex()) {
  return scoreItem(frames, it, { closed: nearClosed(ix) });
}

/**
 * Runs every system on every item.
 * @param {object[]} items from mbrolaCorpus
 * @returns {{perVoice: object[], total: Record<string, object>, enrolErrors: string[]}}
 */
export function evaluateMbrola(items) {
  const keys = loadKeyShapes();
  const total = Object.fromEntries(SYSTEMS.map((s) => [s.key, emptyScore()]));
  const perVoice = [];
  const enrolErrors = [];
  for (const it of items) {
    const sp = enrolProfile(it, 'speaker');
    const pp = enrolProfile(it, 'paper');
    if (sp.error) enrolErrors.push(`${it.name}: speaker model ${sp.error}`);
    if (pp.error) enrolErrors.push(`${it.name}: paper ${pp.error}`);
    const row = { name: it.name, lang: it.lang, sex: it.sex };
    for (const sys of SYSTEMS) {
      const profiles = { speaker: sp.profile, paper: pp.profile };
      // An enrolled system without its enrolment is not scored on that voice.
      if (sys.enrolled && ((sys.key === 'speaker' && !sp.profile) || (sys.key === 'paper' && !pp.profile))) continue;
      const s = scoreFrames(sys.run(it, profiles, keys), it);
      row[sys.key] = s;
      const t = total[sys.key];
      for (const f of ['ok', 'n', 'closedOk', 'closedN', 'labOk', 'labN']) t[f] += s[f];
      for (const a of V5) for (const b of SCORE_OUTPUTS) t.conf[a][b] += s.conf[a][b];
    }
    perVoice.push(row);
  }
  return { perVoice, total, enrolErrors };
}

const pct = (a, b) => (b ? `${(100 * a / b).toFixed(1)}%` : '-');

/**
 * Markdown report of {@link evaluateMbrola}.
 * @param {string} title
 * @param {ReturnType<typeof evaluateMbrola>} r
 */
export function mbrolaMarkdown(title, r) {
  let md = `\n## ${title}\n\n| system | vowel frames | mean over voices | lowest voice | silence closed | bilabials closed |\n|---|---|---|---|---|---|\n`;
  for (const sys of SYSTEMS) {
    const t = r.total[sys.key];
    const accs = r.perVoice.filter((v) => v[sys.key]).map((v) => ({ name: v.name, a: v[sys.key].ok / v[sys.key].n }));
    const mean = accs.reduce((a, x) => a + x.a, 0) / (accs.length || 1);
    const low = accs.reduce((m, x) => (x.a < m.a ? x : m), { a: Infinity, name: '-' });
    md += `| ${sys.title} | ${pct(t.ok, t.n)} (${t.n}) | ${pct(mean, 1)} | ${pct(low.a, 1)} (${low.name}) | ${pct(t.closedOk, t.closedN)} | ${pct(t.labOk, t.labN)} |\n`;
  }
  md += `\nPer voice (vowel frames / silence closed / bilabials closed):\n\n| voice | ${SYSTEMS.map((s) => s.key).join(' | ')} |\n|---|${SYSTEMS.map(() => '---').join('|')}|\n`;
  for (const v of r.perVoice) {
    md += `| ${v.name} (${v.lang}, ${v.sex}) | ${SYSTEMS.map((s) => (v[s.key] ? `${pct(v[s.key].ok, v[s.key].n)} / ${pct(v[s.key].closedOk, v[s.key].closedN)} / ${pct(v[s.key].labOk, v[s.key].labN)}` : 'no enrolment')).join(' | ')} |\n`;
  }
  for (const key of ['speaker', 'speakerNone']) {
    const c = r.total[key].conf;
    md += `\nConfusion, ${SYSTEMS.find((s) => s.key === key).title} (rows: true vowel; recall in the last column):\n\n| true \\ out | ${VOWELS.join(' | ')} | recall |\n|---|${VOWELS.map(() => '---').join('|')}|---|\n`;
    for (const t of V5) {
      const n = VOWELS.reduce((a, p) => a + c[t][p], 0);
      md += `| ${t} | ${VOWELS.map((p) => c[t][p]).join(' | ')} | ${pct(c[t][t], n)} |\n`;
    }
  }
  if (r.enrolErrors.length) md += `\nEnrolments refused: ${r.enrolErrors.join('; ')}.\n`;
  return md;
}
