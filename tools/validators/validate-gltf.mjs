#!/usr/bin/env node
// Validates glTF / GLB files with the Khronos glTF-Validator.
// Usage: node validate-gltf.mjs FILE...
// Prints the error / warning / info / hint counts of each file and every error and warning;
// exits 1 if any file has an error or a warning (or cannot be read), 2 on bad usage.
import { readFile } from 'node:fs/promises';
import { basename } from 'node:path';
import validator from 'gltf-validator';

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate-gltf.mjs FILE...');
  process.exit(2);
}

let failed = 0;
for (const file of files) {
  let report;
  try {
    const bytes = new Uint8Array(await readFile(file));
    report = await validator.validateBytes(bytes, { uri: basename(file), maxIssues: 1000 });
  } catch (err) {
    console.error(`${file}: cannot validate: ${err}`);
    failed += 1;
    continue;
  }
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  console.log(
    `${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`
  );
  // Severity 0 = error, 1 = warning.
  for (const m of messages.filter((m) => m.severity <= 1)) {
    const kind = m.severity === 0 ? 'error' : 'warning';
    console.log(`  ${kind} ${m.code} at ${m.pointer ?? m.offset ?? '?'}: ${m.message}`);
  }
  if (numErrors > 0 || numWarnings > 0) failed += 1;
}
console.log(`${files.length - failed} passed, ${failed} failed`);
process.exit(failed > 0 ? 1 : 0);
