#!/usr/bin/env node
// ONNX Runtime (CPU) on the XFeat backbone export, timed the way `xfeat bench` times our network:
// one input of the network size, warm-up runs first, then the median and p90 of N runs, one
// intra-op thread unless --threads says otherwise. The peer baseline for bench/README.md.
//
// onnxruntime-node is not a dependency of this project: install it outside the tree, e.g.
//   mkdir -p /tmp/ort && (cd /tmp/ort && npm install --ignore-scripts onnxruntime-node)
//   NODE_PATH=/tmp/ort/node_modules bench/ort_bench.js [--model FILE] [--runs 50] [--warmup 3]
//                                                      [--threads 1] [--json]
// (--ignore-scripts: the package ships its CPU binaries; its install script only fetches GPU ones.)
// The default model is $XFEAT_SHARED/weights/xfeat_backbone_352x480.onnx (input 1x1x352x480).
'use strict';
const path = require('path');

function parseArgs(argv) {
  const shared = process.env.XFEAT_SHARED || path.join(__dirname, '..', '..', 'shared');
  const a = {
    model: path.join(shared, 'weights', 'xfeat_backbone_352x480.onnx'),
    runs: 50, warmup: 3, threads: 1, json: false,
  };
  for (let i = 0; i < argv.length; ++i) {
    const k = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${k} takes a value`);
      return argv[++i];
    };
    if (k === '--model') a.model = value();
    else if (k === '--runs') a.runs = parseInt(value(), 10);
    else if (k === '--warmup') a.warmup = parseInt(value(), 10);
    else if (k === '--threads') a.threads = parseInt(value(), 10);
    else if (k === '--json') a.json = true;
    else if (k === '-h' || k === '--help') {
      console.log('usage: ort_bench.js [--model FILE] [--runs N] [--warmup N] [--threads N] [--json]');
      process.exit(0);
    } else throw new Error(`unknown option ${k}`);
  }
  if (!(a.runs >= 1) || !(a.warmup >= 0) || !(a.threads >= 1)) throw new Error('bad --runs/--warmup/--threads');
  return a;
}

function percentile(sorted, p) {
  return sorted[Math.min(sorted.length - 1, Math.round(p * (sorted.length - 1)))];
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  let ort;
  try {
    ort = require('onnxruntime-node');
  } catch (e) {
    console.error('ort_bench.js: onnxruntime-node not found; install it outside the tree and set NODE_PATH ' +
                  '(see the header of this file)');
    process.exit(2);
  }
  const session = await ort.InferenceSession.create(a.model, {
    executionProviders: ['cpu'],
    intraOpNumThreads: a.threads,
    interOpNumThreads: 1,
    executionMode: 'sequential',
    graphOptimizationLevel: 'all',
  });
  const inputName = session.inputNames[0];
  // The export's input is fixed: 1 x 1 x H x W (the name says the size, e.g. _352x480).
  const m = /_(\d+)x(\d+)\.onnx$/.exec(a.model);
  const [h, w] = m ? [parseInt(m[1], 10), parseInt(m[2], 10)] : [352, 480];
  const data = new Float32Array(h * w);
  let state = 12345;  // a fixed pseudo-random image in [0, 1), as opencv_dnn_run.cpp feeds OpenCV
  for (let i = 0; i < data.length; ++i) {
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    data[i] = state / 4294967296;
  }
  const feeds = {[inputName]: new ort.Tensor('float32', data, [1, 1, h, w])};
  const times = [];
  let outputs = null;
  for (let i = 0; i < a.warmup + a.runs; ++i) {
    const t0 = process.hrtime.bigint();
    outputs = await session.run(feeds);
    const t1 = process.hrtime.bigint();
    if (i >= a.warmup) times.push(Number(t1 - t0) / 1e6);
  }
  times.sort((x, y) => x - y);
  const shapes = Object.fromEntries(Object.entries(outputs).map(([k, v]) => [k, v.dims.join('x')]));
  const res = {
    impl: 'onnxruntime-node', version: require('onnxruntime-node/package.json').version,
    model: path.basename(a.model), input: `1x1x${h}x${w}`, threads: a.threads, runs: a.runs,
    forward_ms_median: +percentile(times, 0.5).toFixed(3), forward_ms_p90: +percentile(times, 0.9).toFixed(3),
    outputs: shapes,
  };
  if (a.json) console.log(JSON.stringify(res));
  else console.log(`onnxruntime-node ${res.version}, ${a.threads} intra-op thread: median ${res.forward_ms_median} ms, ` +
                   `p90 ${res.forward_ms_p90} ms over ${a.runs} runs of ${res.model} (${JSON.stringify(shapes)})`);
}

main().catch((e) => {
  console.error(`ort_bench.js: ${e.message}`);
  process.exit(1);
});
