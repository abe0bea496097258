import { startRoomApp } from './room-app.js';

startRoomApp();
