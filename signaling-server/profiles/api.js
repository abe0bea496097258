/**
 * HTTP API under /api/ (profiles: issue "Your own face"). Until that lands, every route answers
 * 404 with a JSON error.
 */

/**
 * @param {object} opts
 * @param {string} opts.dbPath SQLite file (':memory:' for tests)
 * @param {(msg:string) => void} opts.log
 * @returns {{handle:(req, res) => Promise<void>, close:() => void}}
 */
export function createApi({ dbPath, log }) {
  void dbPath;
  void log;
  return {
    async handle(req, res) {
      res.writeHead(404, { 'Content-Type': 'application/json; charset=utf-8' });
      res.end(JSON.stringify({ error: 'ERR_NOT_FOUND', message: `no API route ${req.method} ${req.url}` }));
    },
    close() {},
  };
}
