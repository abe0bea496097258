/**
 * Stable, diff-friendly JSON for the model files: objects indented, arrays of numbers on one line.
 * @module scripts/face/json-format
 */

/**
 * Serialises a value with 2-space indentation, keeping numeric arrays (and arrays of short numeric
 * arrays) on single lines so large tables stay readable.
 * @param {unknown} value
 * @param {string} [indent='']
 * @returns {string}
 */
export function formatJson(value, indent = '') {
  const inner = indent + '  ';
  if (Array.isArray(value)) {
    if (value.every((v) => typeof v === 'number' || typeof v === 'string')) return JSON.stringify(value).replace(/,/g, ', ');
    if (value.every((v) => Array.isArray(v) && v.every((x) => typeof x === 'number'))) {
      return '[\n' + value.map((v) => inner + JSON.stringify(v)).join(',\n') + '\n' + indent + ']';
    }
    return '[\n' + value.map((v) => inner + formatJson(v, inner)).join(',\n') + '\n' + indent + ']';
  }
  if (value && typeof value === 'object') {
    const entries = Object.entries(value);
    if (entries.length === 0) return '{}';
    const flat = entries.every(([, v]) => v === null || typeof v !== 'object' || (Array.isArray(v) && v.length <= 3 && v.every((x) => typeof x === 'number')));
    const oneLine = JSON.stringify(value);
    if (flat && oneLine.length <= 160) return oneLine.replace(/","/g, '", "').replace(/,"/g, ', "').replace(/":/g, '": ');
    return '{\n' + entries.map(([k, v]) => `${inner}${JSON.stringify(k)}: ${formatJson(v, inner)}`).join(',\n') + '\n' + indent + '}';
  }
  return JSON.stringify(value);
}
