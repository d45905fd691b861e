// Validates .glb files with the Khronos glTF validator (npm gltf-validator).
//   node validate.js FILE.glb...
// Prints each file's issue counts by code; exits 1 if any file has an error or a
// warning (infos and hints are printed, not failures), 2 on a usage error.
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');

const SEVERITY = ['error', 'warning', 'info', 'hint'];

async function main(files) {
  if (files.length === 0) {
    console.error('usage: node validate.js FILE.glb...');
    return 2;
  }
  let bad = 0;
  for (const f of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(f)), {
      uri: f, maxIssues: 0, writeTimestamp: false,
    });
    const counts = {};
    for (const m of report.issues.messages) {
      const key = `${m.code} (${SEVERITY[m.severity]})`;
      counts[key] = (counts[key] || 0) + 1;
    }
    const i = report.issues;
    console.log(`${f}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
                `${i.numHints} hints ${JSON.stringify(counts)}`);
    const first = i.messages.find((m) => m.severity <= 1);
    if (first) console.log(`  first: ${first.code} at ${first.pointer}: ${first.message}`);
    if (i.numErrors + i.numWarnings > 0) bad += 1;
  }
  console.log(bad ? `${bad} of ${files.length} files have errors or warnings`
                  : `all ${files.length} files: 0 errors, 0 warnings`);
  return bad ? 1 : 0;
}

main(process.argv.slice(2)).then((rc) => process.exit(rc), (e) => {
  console.error(e);
  process.exit(2);
});
