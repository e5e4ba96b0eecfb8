// Runs the Khronos glTF-Validator on one asset and prints its report as JSON.
//
// Usage: node validate.mjs --package <dir of gltf-validator> --uri <name>
//                          [--base-dir <dir>] [--allow-outside <dir>]...
//                          [--format glb|gltf] <file | ->
//
// "-" reads the asset from stdin. External resources (.bin, images) are read
// relative to --base-dir; without it they are reported as not loaded. The
// rule is vrz's reader's (vrz_cli/io/inputs.py): a resource is read only when
// its real path (symbolic links resolved) lies inside --base-dir or one of
// the --allow-outside folders, and only when it is a regular file (a FIFO
// would block, a device would stream forever); anything else is reported by
// the validator as an IO_ERROR naming the reason.
// Exit codes: 0 report printed, 2 bad arguments, 3 the validator rejected
// the input outright (the message is printed as {"rejected": ...}).

import { constants } from "node:fs";
import { open, readFile, realpath } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import process from "node:process";

function parseArguments(argv) {
  const options = { package: null, uri: null, baseDir: null, allowOutside: [], format: null, input: null };
  for (let i = 0; i < argv.length; i += 1) {
    const argument = argv[i];
    const next = () => {
      i += 1;
      if (i >= argv.length) throw new Error(`${argument} needs a value`);
      return argv[i];
    };
    if (argument === "--package") options.package = next();
    else if (argument === "--uri") options.uri = next();
    else if (argument === "--base-dir") options.baseDir = next();
    else if (argument === "--allow-outside") options.allowOutside.push(next());
    else if (argument === "--format") options.format = next();
    else if (options.input === null) options.input = argument;
    else throw new Error(`unexpected argument ${JSON.stringify(argument)}`);
  }
  if (!options.package || options.input === null) throw new Error("--package and an input are required");
  return options;
}

async function readStdin() {
  const chunks = [];
  for await (const chunk of process.stdin) chunks.push(chunk);
  return Buffer.concat(chunks);
}

// Largest resource read (the reader's limit for a GLB, 2^32 - 1 bytes, is
// beyond what Node can hold in one buffer; 2 GiB is beyond any real asset).
const MAX_RESOURCE_BYTES = 2 ** 31 - 1;

function inside(candidate, folder) {
  return candidate === folder || candidate.startsWith(folder.endsWith(path.sep) ? folder : folder + path.sep);
}

async function loadResource(uri, baseDir, allowOutside) {
  if (baseDir === null) throw new Error(`no base folder to resolve ${JSON.stringify(uri)}`);
  let decoded;
  try {
    decoded = decodeURIComponent(uri);
  } catch {
    throw new Error(`uri ${JSON.stringify(uri)} is not valid percent-encoding`);
  }
  if (decoded.includes("\0")) throw new Error(`uri ${JSON.stringify(uri)} contains a NUL character`);
  const base = await realpath(baseDir);
  const roots = [base];
  for (const folder of allowOutside) {
    try {
      roots.push(await realpath(folder));
    } catch {
      // A folder that does not exist allows nothing.
    }
  }
  const location = path.resolve(base, decoded);
  // realpath fails for a missing file: the validator reports that as IO_ERROR too.
  const real = await realpath(location);
  if (!roots.some((root) => inside(real, root))) {
    throw new Error(`uri ${JSON.stringify(uri)} leaves the folder of the glTF file (${base}); ` +
      "files outside it are read only from folders given with --allow-outside");
  }
  const handle = await open(real, constants.O_RDONLY | constants.O_NONBLOCK);
  try {
    const info = await handle.stat();
    if (!info.isFile()) throw new Error(`uri ${JSON.stringify(uri)} is not a regular file`);
    if (info.size > MAX_RESOURCE_BYTES) throw new Error(`uri ${JSON.stringify(uri)} is larger than ${MAX_RESOURCE_BYTES} bytes`);
    const data = new Uint8Array(info.size);
    let filled = 0;
    while (filled < info.size) {
      const { bytesRead } = await handle.read(data, filled, info.size - filled, filled);
      if (bytesRead === 0) break;
      filled += bytesRead;
    }
    return data.subarray(0, filled);
  } finally {
    await handle.close();
  }
}

async function main() {
  let options;
  try {
    options = parseArguments(process.argv.slice(2));
  } catch (error) {
    process.stderr.write(`validate.mjs: ${error.message}\n`);
    return 2;
  }
  // The package is loaded from an explicit folder so the caller decides which
  // installation is used, independent of this script's location.
  const require = createRequire(import.meta.url);
  const validator = require(path.resolve(options.package));
  const asset = options.input === "-" ? await readStdin() : await readFile(options.input);
  const baseDir = options.baseDir;
  const validationOptions = {
    uri: options.uri ?? (options.input === "-" ? "<stdin>" : path.basename(options.input)),
    maxIssues: 0,
    writeTimestamp: false,
    externalResourceFunction: (uri) => loadResource(uri, baseDir, options.allowOutside),
  };
  if (options.format) validationOptions.format = options.format;
  try {
    const report = await validator.validateBytes(new Uint8Array(asset), validationOptions);
    process.stdout.write(JSON.stringify(report) + "\n");
    return 0;
  } catch (error) {
    process.stdout.write(JSON.stringify({ rejected: String(error) }) + "\n");
    return 3;
  }
}

process.exitCode = await main();
