#!/usr/bin/env node
// Entry point of `npm start`: serves the app and the relay on PORT (default 8080).
import { createServer } from './server.js';
import { optionsFromEnv } from './config.js';

const port = Number(process.env.PORT ?? 8080);
if (!Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`PORT must be an integer 0-65535, got ${JSON.stringify(process.env.PORT)}`);
  process.exit(2);
}

let options;
try {
  options = optionsFromEnv();
} catch (err) {
  console.error(err.message);
  process.exit(2);
}

try {
  const server = await createServer({ port, host: process.env.HOST ?? '0.0.0.0', ...options });
  console.log(`cyberspace is up: open ${server.url}/ (deep link: ${server.url}/r/lobby?name=You)`);
  const stop = async () => {
    await server.close();
    process.exit(0);
  };
  process.on('SIGINT', stop);
  process.on('SIGTERM', stop);
} catch (err) {
  if (err.code === 'EADDRINUSE') console.error(`port ${port} is in use: stop the other server or set PORT=…`);
  else console.error(err);
  process.exit(1);
}
