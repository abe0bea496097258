/**
 * Cell coordinates are clamped to -CELL_LIMIT..CELL_LIMIT - 1, the range the cell key encodes:
 * keys stay below 2^30, small integers that V8 hashes without a heap number (the world's
 * +-10 km, DEFAULT_LIMITS.worldExtent, is +-667 cells of 15 m).
 */
export const CELL_LIMIT = 16384;

const KEY_STRIDE = 2 * CELL_LIMIT;

const clampCell = (c) => Math.max(-CELL_LIMIT, Math.min(CELL_LIMIT - 1, c));

/**
 * Spatial grid of a room's members for interest management: a message reaches the members in the
 * cells around its sender, so its cost grows with the crowd nearby, not with the whole room.
 *
 * Robust against any coordinates (issue 16 item 3: a forged x = 1e18 from another relay made
 * forEachNear loop for ever): cell indices are clamped to the key's range, non-finite ones go to
 * cell 0, and a query never visits more cells than are occupied.
 */
export class InterestGrid {
  /** @param {number} cellSizeM */
  constructor(cellSizeM) {
    this.cellSizeM = cellSizeM;
    /** Members by cell key, as arrays (a cell is walked for every message sent near it; an
     * array walks faster than a Set, and a member leaves its cell by swapping with the last).
     * @type {Map<number, object[]>} */
    this.cells = new Map();
    /** @type {Map<object, {key: number, index: number}>} member -> its cell key and index in it */
    this.where = new Map();
  }

  key(cx, cz) {
    return (cx + CELL_LIMIT) * KEY_STRIDE + (cz + CELL_LIMIT);
  }

  /** The clamped cell index of coordinate `v` (metres); 0 for a non-finite one. */
  cellIndex(v) {
    const c = Math.floor(v / this.cellSizeM);
    return Number.isFinite(c) ? clampCell(c) : 0;
  }

  /** Puts a member in the cell of its `position` (moving it if it changed cell). */
  place(member) {
    const k = this.key(this.cellIndex(member.position[0]), this.cellIndex(member.position[2]));
    const at = this.where.get(member);
    if (at?.key === k) return;
    if (at) this.#leaveCell(at);
    let cell = this.cells.get(k);
    if (!cell) this.cells.set(k, (cell = []));
    this.where.set(member, { key: k, index: cell.length });
    cell.push(member);
  }

  /** @param {object} member */
  remove(member) {
    const at = this.where.get(member);
    if (!at) return;
    this.#leaveCell(at);
    this.where.delete(member);
  }

  /** Takes the member at `at` out of its cell: the cell's last member moves into its slot. */
  #leaveCell(at) {
    const cell = this.cells.get(at.key);
    const last = cell.pop();
    if (at.index < cell.length) {
      cell[at.index] = last;
      this.where.get(last).index = at.index;
    }
    if (cell.length === 0) this.cells.delete(at.key);
  }

  /** How many members the grid holds. */
  get size() {
    return this.where.size;
  }

  /**
   * Calls `fn` for every member in the cells that overlap the square of half-side `radiusM` around
   * (x, z) — a superset of those within `radiusM`; the caller checks the exact distance.
   */
  forEachNear(x, z, radiusM, fn) {
    if (!Number.isFinite(x) || !Number.isFinite(z) || !Number.isFinite(radiusM) || radiusM < 0) return;
    const s = this.cellSizeM;
    const x0 = clampCell(Math.floor((x - radiusM) / s));
    const x1 = clampCell(Math.floor((x + radiusM) / s));
    const z0 = clampCell(Math.floor((z - radiusM) / s));
    const z1 = clampCell(Math.floor((z + radiusM) / s));
    if ((x1 - x0 + 1) * (z1 - z0 + 1) > this.cells.size) {
      // More cells in range than are occupied: walk the occupied ones instead.
      for (const [k, cell] of this.cells) {
        const cx = Math.floor(k / KEY_STRIDE) - CELL_LIMIT;
        const cz = (k % KEY_STRIDE) - CELL_LIMIT;
        if (cx >= x0 && cx <= x1 && cz >= z0 && cz <= z1) for (let i = 0; i < cell.length; i++) fn(cell[i]);
      }
      return;
    }
    for (let cx = x0; cx <= x1; cx++) {
      for (let cz = z0; cz <= z1; cz++) {
        const cell = this.cells.get(this.key(cx, cz));
        if (cell) for (let i = 0; i < cell.length; i++) fn(cell[i]);
      }
    }
  }
}
