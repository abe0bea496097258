/**
 * Spatial grid of a room's members for interest management: a message reaches the members in the
 * cells around its sender, so its cost grows with the crowd nearby, not with the whole room.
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
    return (cx + 32768) * 65536 + (cz + 32768);
  }

  /** Puts a member in the cell of its `position` (moving it if it changed cell). */
  place(member) {
    const k = this.key(Math.floor(member.position[0] / this.cellSizeM), Math.floor(member.position[2] / this.cellSizeM));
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
    const s = this.cellSizeM;
    const x0 = Math.floor((x - radiusM) / s);
    const x1 = Math.floor((x + radiusM) / s);
    const z0 = Math.floor((z - radiusM) / s);
    const z1 = Math.floor((z + radiusM) / s);
    for (let cx = x0; cx <= x1; cx++) {
      for (let cz = z0; cz <= z1; cz++) {
        const cell = this.cells.get(this.key(cx, cz));
        if (cell) for (const m of cell) fn(m);
      }
    }
  }
}
