#!/usr/bin/env node
// Writes tests/net/data/tfjs-reference.json: what TensorFlow.js itself
// (npm @tensorflow/tfjs, its plain-JavaScript CPU backend) computes for the
// MediaPipe models on the crops test_tfjs_import feeds gst-pose. The outputs in
// that file come from here, never from gst-pose's code.
//
//   node tests/tfjs-reference/run-reference.js CROPS_DIR [MODELS_DIR]
//
// CROPS_DIR holds <model>.rgb (RGB bytes, size x size, as the fixture's cases
// describe), written by
//   GST_POSE_TFJS_DUMP_DIR=CROPS_DIR build/tests/net/test_tfjs_import
// MODELS_DIR defaults to the source tree's models/mediapipe-tfjs
// (scripts/fetch-model.sh). See tests/tfjs-reference/README.md.
'use strict';
const fs = require('fs');
const path = require('path');
const tf = require('@tensorflow/tfjs');

const here = __dirname;
const cropsDir = process.argv[2];
const modelsDir = process.argv[3] || path.join(here, '..', '..', 'models', 'mediapipe-tfjs');
const fixture = path.join(here, '..', 'net', 'data', 'tfjs-reference.json');
if (!cropsDir) {
  console.error('usage: run-reference.js CROPS_DIR [MODELS_DIR]');
  process.exit(2);
}

// FNV-1a 64 of the crop bytes: the test checks it got the same input.
function fnv1a64(bytes) {
  let h = 0xcbf29ce484222325n;
  const prime = 0x100000001b3n, mask = (1n << 64n) - 1n;
  for (const b of bytes) {
    h ^= BigInt(b);
    h = (h * prime) & mask;
  }
  return h.toString(16);
}

// A graph model from its .json and the shards its manifest names (no file://
// handler in the pure-JS package).
function handler(jsonPath) {
  return {
    load: async () => {
      const model = JSON.parse(fs.readFileSync(jsonPath, 'utf8'));
      const specs = [], buffers = [];
      for (const group of model.weightsManifest) {
        for (const p of group.paths) buffers.push(fs.readFileSync(path.join(path.dirname(jsonPath), p)));
        specs.push(...group.weights);
      }
      const all = Buffer.concat(buffers);
      return {
        modelTopology: model.modelTopology,
        format: model.format,
        generatedBy: model.generatedBy,
        convertedBy: model.convertedBy,
        signature: model.signature,
        weightSpecs: specs,
        weightData: all.buffer.slice(all.byteOffset, all.byteOffset + all.byteLength),
      };
    },
  };
}

async function main() {
  await tf.setBackend('cpu');
  const ref = JSON.parse(fs.readFileSync(fixture, 'utf8'));
  for (const c of ref.cases) {
    const size = c.input.size;
    const rgb = fs.readFileSync(path.join(cropsDir, c.model + '.rgb'));
    if (rgb.length !== size * size * 3) throw new Error(c.model + '.rgb is not ' + size + 'x' + size + ' RGB');
    const model = await tf.loadGraphModel(handler(path.join(modelsDir, c.model + '.json')));
    // RGB float in [0, 1], NHWC (the models' input, models/mediapipe-tfjs README).
    const x = tf.tensor4d(Float32Array.from(rgb, (v) => v / 255), [1, size, size, 3]);
    const names = model.outputs.map((o) => o.name);
    const outs = model.execute(x, names);
    c.input.fnv1a64 = fnv1a64(rgb);
    c.outputs = {};
    names.forEach((n, k) => {
      // float32 values, 9 significant digits: exactly what tfjs computed.
      c.outputs[n.replace(/:0$/, '')] = Array.from(outs[k].dataSync(), (v) => Number(v.toPrecision(9)));
    });
    console.log(c.model + ': ' + names.join(', '));
  }
  ref.generated_by = 'tests/tfjs-reference/run-reference.js: @tensorflow/tfjs ' + tf.version.tfjs +
                     ', backend ' + tf.getBackend() + ', node ' + process.version;
  // One line per array of numbers.
  const text = JSON.stringify(ref, null, 1).replace(/\[[-0-9.e,\s]*\]/g, (a) => a.replace(/\s+/g, ''));
  fs.writeFileSync(fixture, text + '\n');
  console.log('wrote ' + fixture);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
