/** Cell coordinates are clamped to -CELL_LIMIT..CELL_LIMIT - 1, the range the cell key encodes. */
export const CELL_LIMIT = 32768;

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
    /** @type {Map<number, Set<object>>} */
    this.cells = new Map();
    /** @type {Map<object, number>} member -> cell key */
    this.where = new Map();
  }

  key(cx, cz) {
    return (cx + CELL_LIMIT) * 65536 + (cz + CELL_LIMIT);
  }

  /** The clamped cell index of coordinate `v` (metres); 0 for a non-finite one. */
  cellIndex(v) {
    const c = Math.floor(v / this.cellSizeM);
    return Number.isFinite(c) ? clampCell(c) : 0;
  }

  /** Puts a member in the cell of its `position` (moving it if it changed cell). */
  place(member) {
    const k = this.key(this.cellIndex(member.position[0]), this.cellIndex(member.position[2]));
    const old = this.where.get(member);
    if (old === k) return;
    if (old !== undefined) {
      const was = this.cells.get(old);
      was.delete(member);
      if (was.size === 0) this.cells.delete(old);
    }
    let cell = this.cells.get(k);
    if (!cell) this.cells.set(k, (cell = new Set()));
    cell.add(member);
    this.where.set(member, k);
  }

  /** @param {object} member */
  remove(member) {
    const k = this.where.get(member);
    if (k === undefined) return;
    const cell = this.cells.get(k);
    cell.delete(member);
    if (cell.size === 0) this.cells.delete(k);
    this.where.delete(member);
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
        const cx = Math.floor(k / 65536) - CELL_LIMIT;
        const cz = (k % 65536) - CELL_LIMIT;
        if (cx >= x0 && cx <= x1 && cz >= z0 && cz <= z1) for (const m of cell) fn(m);
      }
      return;
    }
    for (let cx = x0; cx <= x1; cx++) {
      for (let cz = z0; cz <= z1; cz++) {
        const cell = this.cells.get(this.key(cx, cz));
        if (cell) for (const m of cell) fn(m);
      }
    }
  }
}
