/**
 * The people in the room as the people panel lists them: everyone's display label (a name that
 * more than one person in the room uses gets a short suffix from the user's id, the same in every
 * client's view, since every client sees the same ids) and the panel's order. Plain data, no DOM.
 * @module web/world/people
 */

/**
 * The suffix that tells apart people of the same name: `#` and the id's low 20 bits (the relay's
 * own counter in signaling-server/server.js: 1, 2, 3… on a single server), or the whole id
 * where two of them share those bits (users of different relays of a cluster).
 * @param {number} id
 * @param {readonly number[]} sameNameIds the ids of everyone of that name, `id` included
 * @returns {string}
 */
export function idSuffix(id, sameNameIds) {
  const low = (n) => n & 0xfffff;
  const clash = sameNameIds.some((o) => o !== id && low(o) === low(id));
  return `#${clash ? id : low(id)}`;
}

/**
 * Display labels: the name itself, or `name #<id>` for a name (compared case-insensitively, after
 * NFC) that more than one person present uses.
 * @param {readonly {id:number, name:string}[]} people everyone present, this user included
 * @returns {Map<number, string>} label by id
 */
export function displayLabels(people) {
  const byName = new Map();
  for (const p of people) {
    const key = nameKey(p.name);
    if (!byName.has(key)) byName.set(key, []);
    byName.get(key).push(p.id);
  }
  const labels = new Map();
  for (const p of people) {
    const same = byName.get(nameKey(p.name));
    labels.set(p.id, same.length > 1 ? `${p.name} ${idSuffix(p.id, same)}` : p.name);
  }
  return labels;
}

/**
 * The panel's order: this user first, then everyone else by label (locale order, case-insensitive),
 * ties by id.
 * @template {{id:number, self?:boolean, label:string}} T
 * @param {readonly T[]} rows
 * @returns {T[]} a sorted copy
 */
export function sortPeople(rows) {
  return rows.slice().sort((a, b) => (Number(Boolean(b.self)) - Number(Boolean(a.self)))
    || a.label.localeCompare(b.label, undefined, { sensitivity: 'base' }) || a.id - b.id);
}

function nameKey(name) {
  return String(name).normalize('NFC').toLocaleLowerCase();
}
