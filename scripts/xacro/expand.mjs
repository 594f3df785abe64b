// Expands a robot's .xacro file into URDF for cellplan (src/io/xacro.cpp), with the npm
// package xacro-parser doing the expansion. Request on stdin (JSON):
//   {file, args: {name: value}, packages: {name: folder}, roots: [folder]}
// Answer on stdout (JSON): {urdf, files} -- the URDF text and every file read -- or, with
// exit status 2, {error: {file, line, message}} (line 0 when it cannot be told).
//
// What this adds to xacro-parser, each as xacro itself does it:
//  - $(find NAME) from the folders cellplan resolved (robot.packages, ROS_PACKAGE_PATH,
//    the ancestors' package.xml), and files read only inside `roots` (the description's
//    folder, the cell's, the packages'): a description must not read the user's files.
//  - xacro.load_yaml / load_yaml, with YAML's !degrees and !radians tags.
//  - Dictionaries and lists from load_yaml passed through expressions: xacro-parser
//    substitutes properties as text, so such a value travels under a generated name.
//  - d['a']['b'] written as a call with spaced arguments: xacro-parser's own rewrite
//    joins them with bare commas and then does not substitute d.
//  - A property set with scope="parent" is visible in the macro that set it (xacro-parser
//    copies the parent's properties when a macro starts).
//  - A macro parameter's default ^ (the caller's property of the same name).
import fs from 'fs';
import path from 'path';
import YAML from 'yaml';
import { DOMParser, XMLSerializer } from '@xmldom/xmldom';
import { XacroParser } from 'xacro-parser';

globalThis.DOMParser = DOMParser;

const request = JSON.parse(fs.readFileSync(0, 'utf8'));
const texts = new Map();  // file -> text as given to xacro-parser (same lines as on disk)

const roots = (request.roots || []).map(r => fs.realpathSync(r));
let readFailure = '';  // why the last file could not be read (xacro-parser's message omits it)
function readAllowed(file) {
    try {
        const real = fs.realpathSync(file);
        if (!roots.some(r => real === r || real.startsWith(r.endsWith(path.sep) ? r : r + path.sep))) {
            throw new Error(`${file} is outside the folders a description may read (its own folder, the cell's, `
                + `the packages'): refused`);
        }
        return fs.readFileSync(real, 'utf8');
    } catch (e) {
        readFailure = e.code === 'ENOENT' ? `${file}: no such file` : e.message;
        throw new Error(readFailure);
    }
}

const key = String.raw`\[\s*('[^']*'|"[^"]*"|-?\d+)\s*\]`;
const access = new RegExp(String.raw`([A-Za-z_][\w.]*)((?:${key})+)`, 'g');
// A macro parameter's default ^ (the caller's property of that name) written as
// ${name}: xacro-parser evaluates defaults in the caller's scope, and refuses ^.
const passThrough = text => text.replace(/\bparams\s*=\s*("[^"]*"|'[^']*')/g,
    params => params.replace(/(^|[\s"'])([A-Za-z_]\w*):=\^(?=[\s"']|$)/g, (m, lead, name) => `${lead}${name}:=\${${name}}`));
const rewrite = text => passThrough(text).replace(/\$\{[^{}]*\}/g, expr => expr.replace(access, (m, name, keys) => {
    const ks = [...keys.matchAll(new RegExp(key, 'g'))].map(k => k[1]);
    return `__read_property__( ${name} , ${ks.join(' , ')} )`;
}));
function load(file) {
    const text = rewrite(readAllowed(file));
    texts.set(path.resolve(file), text);
    return text;
}

const handles = {};
function named(v) {
    if (v !== null && typeof v === 'object' && !Object.prototype.hasOwnProperty.call(v, 'toString')) {
        const name = `__value_${Object.keys(handles).length}__`;
        handles[name] = v;
        Object.defineProperty(v, 'toString', { value: () => name, enumerable: false });
    }
    return v;
}
const angle = (tag, k) => ({ tag, resolve: s => Number(s) * k });
function loadYaml(file) {
    const f = path.resolve(currentFolder, String(file));
    const text = readAllowed(f);
    texts.set(f, text);
    return named(YAML.parse(text, { customTags: [angle('!degrees', Math.PI / 180), angle('!radians', 1)] }));
}

const parentOf = o => {
    for (let p = o; p; p = Object.getPrototypeOf(p)) {
        const s = Object.getOwnPropertySymbols(p).find(x => x.description === 'parent');
        if (s) return p[s];
    }
    return undefined;
};
const lookup = (o, name) => {
    // The global scope is its own parent in xacro-parser.
    for (let s = o, seen = new Set(); s && !seen.has(s); seen.add(s), s = parentOf(s)) {
        if (name in s) return { found: true, value: s[name] };
    }
    return { found: false };
};
const scoped = vars => new Proxy(vars, {
    has: (t, name) => (typeof name === 'string' ? lookup(t, name).found : name in t),
    get: (t, name) => (typeof name === 'string' && !(name in t) ? lookup(t, name).value : t[name]),
});

const file = path.resolve(request.file);
let currentFolder = path.dirname(file);
const parser = new XacroParser();
parser.workingPath = currentFolder + '/';
parser.arguments = request.args || {};
parser.getFileContents = async p => load(p);
parser.rospackCommands = {
    find: name => {
        const folder = (request.packages || {})[name];
        if (!folder) {
            throw new Error(`package '${name}' not found: give its folder in the cell's robot.packages, in `
                + 'ROS_PACKAGE_PATH, or keep the description inside its package (a folder with its package.xml)');
        }
        return folder;
    },
};
const ep = parser.expressionParser;
const read = ep.functions.__read_property__;
ep.functions.__read_property__ = (...a) => {
    const v = read(...a);
    if (v === undefined) throw new Error(`no key ${a.slice(1).map(k => `['${k}']`).join('')} in that dictionary`);
    return named(v);
};
ep.functions.load_yaml = loadYaml;
const evaluate = ep.evaluate.bind(ep);
ep.evaluate = (expr, vars) =>
    evaluate(expr, scoped(Object.assign(Object.create(vars || {}), handles, { xacro: { load_yaml: loadYaml } })));

// Where an error's subject stands: the first line of a file read that holds it.
function locate(message) {
    const needles = [];
    const quoted = /expression "([^"]*)"/.exec(message);
    if (quoted) needles.push(quoted[1].trim());
    const macro = /Cannot find macro "([^"]+)"/.exec(message);
    if (macro) needles.push(`xacro:${macro[1]}`);
    const arg = /substitution argument (\S+)/.exec(message);
    if (arg) needles.push(`$(arg ${arg[1]}`);
    const pkg = /package '([^']+)'/.exec(message);
    if (pkg) needles.push(`$(find ${pkg[1]})`);
    const inc = /included file: (.*)$/m.exec(message);
    if (inc) needles.push(path.basename(inc[1].trim()));
    const outside = /^(\S+) is outside/.exec(message);
    if (outside) needles.push(path.basename(outside[1]));
    for (const n of needles) {
        for (const [f, text] of texts) {
            const i = text.indexOf(n);
            if (i >= 0) return { file: f, line: text.slice(0, i).split('\n').length };
        }
    }
    return { file, line: 0 };
}

// The expression as the file writes it (d['a']['b'], not the call it was rewritten to).
const unrewrite = text => text.replace(/__read_property__\( (\S+) , (.*?) \)/g,
    (m, name, keys) => name + keys.split(' , ').map(k => `[${k}]`).join(''));

function fail(e) {
    let message = String((e && e.message) || e).replace(/^XacroParser: /gm, '').replace(/\.?\s*\n\s*/g, ': ');
    const refused = /.* is outside the folders.*|package '[^']+' not found.*/.exec(message);
    const where = locate(message);
    if (refused && message.includes('Cannot run rospack command')) message = refused[0];
    if (message.includes('Could not load included file') && readFailure) message = `cannot include ${readFailure}`;
    message = unrewrite(message);
    if (/parse error|is not a function|undefined variable: (if|else|for|in|split|join)\b/.test(message)) {
        message += ' (xacro-parser evaluates arithmetic, comparisons, pi and the math functions, not Python: no '
            + "'a if c else b', no methods such as .split(), no comprehensions; expand this file where ROS is installed "
            + '(xacro FILE > robot.urdf, or CELLPLAN_XACRO=xacro) and name the .urdf)';
    }
    process.stdout.write(JSON.stringify({ error: { file: where.file, line: where.line, message } }));
    process.exit(2);
}

try {
    const doc = await parser.parse(load(file));
    const urdf = new XMLSerializer().serializeToString(doc);
    process.stdout.write(JSON.stringify({ urdf, files: [...texts.keys()] }));
} catch (e) {
    fail(e);
}
