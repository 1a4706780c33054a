// Command-line options of the browser tools: `--name value` and `--flag`, checked against a table.
// Bad input (an unknown option, a missing or malformed value) prints one line naming it and exits 2.
'use strict';

// spec: { name: { kind: 'int'|'number'|'string'|'flag', default, min, required } }
function parseOptions(tool, spec, argv = process.argv.slice(2)) {
  const fail = (text) => {
    process.stderr.write(`${tool}: ${text}\n`);
    process.exit(2);
  };
  const out = {};
  for (const [name, s] of Object.entries(spec)) out[name] = s.kind === 'flag' ? false : s.default;
  for (let i = 0; i < argv.length; ++i) {
    const arg = argv[i];
    if (arg === '--help' || arg === '-h') {
      process.stdout.write(usage(tool, spec));
      process.exit(0);
    }
    const name = arg.startsWith('--') ? arg.slice(2) : null;
    const s = name !== null ? spec[name] : undefined;
    if (!s) fail(`unknown argument '${arg}' (see --help)`);
    if (s.kind === 'flag') { out[name] = true; continue; }
    if (i + 1 >= argv.length) fail(`--${name} needs a value`);
    out[name] = valueOf(name, s, argv[++i], fail);
  }
  for (const [name, s] of Object.entries(spec))
    if (s.required && out[name] === undefined) fail(`--${name} is required`);
  return out;
}

function valueOf(name, s, text, fail) {
  if (s.kind === 'string') return text;
  const v = Number(text);
  if (text.trim() === '' || !Number.isFinite(v) || (s.kind === 'int' && !Number.isInteger(v)))
    fail(`--${name} '${text}': not ${s.kind === 'int' ? 'an integer' : 'a number'}`);
  if (s.min !== undefined && v < s.min) fail(`--${name} ${text}: at least ${s.min}`);
  if (s.max !== undefined && v > s.max) fail(`--${name} ${text}: at most ${s.max}`);
  return v;
}

function usage(tool, spec) {
  const lines = Object.entries(spec).map(([name, s]) => {
    const value = s.kind === 'flag' ? '' : ` ${s.kind.toUpperCase()}`;
    const def = s.default !== undefined ? ` (default ${s.default})` : '';
    return `  --${name}${value}  ${s.help || ''}${def}${s.required ? ' (required)' : ''}`;
  });
  return `usage: node ${tool}.js [options]\n${lines.join('\n')}\n`;
}

module.exports = { parseOptions };
