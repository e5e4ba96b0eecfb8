// Runs the Khronos glTF-Validator on one asset and prints its report as JSON.
//
// Usage: node validate.mjs --package <dir of gltf-validator> --uri <name>
//                          [--base-dir <dir>] [--format glb|gltf] <file | ->
//
// "-" reads the asset from stdin. External resources (.bin, images) are read
// relative to --base-dir; without it they are reported as not loaded.
// Exit codes: 0 report printed, 2 bad arguments, 3 the validator rejected
// the input outright (the message is printed as {"rejected": ...}).

import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import process from "node:process";

function parseArguments(argv) {
  const options = { package: null, uri: null, baseDir: null, format: null, input: null };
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
    externalResourceFunction: (uri) => {
      if (baseDir === null) return Promise.reject(new Error(`no base folder to resolve ${uri}`));
      return readFile(path.resolve(baseDir, decodeURIComponent(uri))).then((data) => new Uint8Array(data));
    },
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
