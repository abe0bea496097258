// Child process for store.test.js: writes profiles (one transaction each) and prints each id
// after its commit returned, until it is killed with SIGKILL. `node --test test/` also picks this
// file up (it lives under test/) and runs it without arguments: then it does nothing.
import { ProfileStore } from '../../signaling-server/profiles/store.js';
import { makePng } from './fixtures.js';

const dbPath = process.argv[2];
if (!dbPath) process.exit(0);
const store = new ProfileStore(dbPath);
const texture = { bytes: makePng(256, 256), type: 'image/png', width: 256, height: 256 };
const blob = Buffer.alloc(200 * 1024, 7); // the size of a real photo texture, so the kill lands mid-write
for (let i = 0; ; i++) {
  const { id, token } = store.create({ name: `user ${i}`, avatar: { kind: 'cartoon', style: 'cartoon' }, texture: { ...texture, bytes: Buffer.concat([texture.bytes, blob]) } });
  store.update(id, token, { name: `user ${i} renamed` });
  process.stdout.write(`${id} ${i}\n`);
}
