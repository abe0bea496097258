import test from 'node:test';
import assert from 'node:assert/strict';
import { displayLabels, idSuffix, sortPeople } from '../../../web/world/people.js';

test('a name used once is shown as it is; a shared one gets its id, the same in every view', () => {
  const room = [{ id: 1, name: 'Aiko' }, { id: 2, name: 'Bob' }, { id: 5, name: 'Aiko' }];
  const labels = displayLabels(room);
  assert.deepEqual([...labels.entries()], [[1, 'Aiko #1'], [2, 'Bob'], [5, 'Aiko #5']]);
  // Another client lists the same people in another order: the same labels.
  assert.deepEqual(displayLabels(room.slice().reverse()), labels);
  // Once one of them leaves, the other needs no suffix.
  assert.equal(displayLabels(room.slice(1)).get(5), 'Aiko');
});

test('names differing only in case or normalisation count as the same', () => {
  const labels = displayLabels([{ id: 3, name: 'aiko' }, { id: 4, name: 'AIKO' }, { id: 6, name: 'Ame\u0301lie' }, { id: 7, name: 'Am\u00e9lie' }]);
  assert.deepEqual([...labels.values()], ['aiko #3', 'AIKO #4', 'Ame\u0301lie #6', 'Am\u00e9lie #7']);
});

test('cluster ids (relay number in the high bits) are shortened to the relay counter unless that clashes', () => {
  const a = (7 << 20) + 12;
  const b = (9 << 20) + 13;
  assert.equal(idSuffix(a, [a, b]), '#12');
  const c = (9 << 20) + 12;
  assert.equal(idSuffix(a, [a, c]), `#${a}`);
});

test('the panel lists this user first, then the others by label', () => {
  const rows = sortPeople([{ id: 4, label: 'carol' }, { id: 9, label: 'Zed', self: true }, { id: 2, label: 'Bob' }, { id: 1, label: 'bob' }]);
  assert.deepEqual(rows.map((r) => r.id), [9, 1, 2, 4]);
});
