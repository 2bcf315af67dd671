#!/usr/bin/env python3
"""Cross-check of gst-pose-eval's COCO keypoint metric against an independent one.

tools/coco_eval.cpp (through tests/eval/coco_eval_stats.cpp) and
coco_keypoints_reference.py compute the ten summary numbers for the same files;
they must agree to 1e-12 (summation order differs, nothing else may). Cases:
seeded random data sets made here (crowd regions, unlabelled people, all three
area ranges, more than 20 results per image, tied scores, results on images
without people, placeholder keypoints) and, when ../shared/data/eval is there,
every shared annotation file with seeded perturbed results.

  test_coco_cross_check.py COCO_EVAL_STATS [SHARED_EVAL_DIR]
"""

import json
import os
import random
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import coco_keypoints_reference as reference  # noqa: E402

STATS = None
SHARED_EVAL = None
NAMES = ["AP", "AP50", "AP75", "APm", "APl", "AR", "AR50", "AR75", "ARm", "ARl"]


def person(rng, x, y, w, h, labelled):
    kps = []
    for k in range(17):
        if k < labelled:
            kps += [x + rng.uniform(0, w), y + rng.uniform(0, h), rng.choice([1, 2])]
        else:
            kps += [0, 0, 0]
    return kps


def synthetic_dataset(rng, n_images):
    ds = {"images": [], "annotations": [], "categories": [{"id": 1, "name": "person"}]}
    ann_id = 1
    for i in range(n_images):
        image_id = 1000 + i * 7
        ds["images"].append({"id": image_id, "file_name": "%d.jpg" % image_id,
                             "width": 640, "height": 480})
        for _ in range(rng.choice([0, 1, 2, 3, 5])):
            side = rng.choice([20, 50, 80, 150, 300])  # small, medium and large areas
            w, h = side * rng.uniform(0.4, 1.0), side
            x, y = rng.uniform(0, 640 - w), rng.uniform(0, 480 - h)
            labelled = rng.choice([0, 3, 10, 17, 17])
            crowd = rng.random() < 0.1
            kps = person(rng, x, y, w, h, labelled)
            ds["annotations"].append({
                "id": ann_id, "image_id": image_id, "category_id": 1,
                "iscrowd": 1 if crowd else 0,
                "num_keypoints": sum(1 for v in kps[2::3] if v > 0),
                "area": w * h * rng.uniform(0.5, 0.9), "bbox": [x, y, w, h],
                "keypoints": kps})
            ann_id += 1
    return ds


def perturbed_results(rng, ds, extra_per_image=3, tie_scores=False):
    results = []
    for a in ds["annotations"]:
        if rng.random() < 0.15:
            continue  # missed person
        scale = max(a["bbox"][2], a["bbox"][3])
        kps = []
        for k in range(17):
            gx, gy, gv = a["keypoints"][3 * k:3 * k + 3]
            if gv == 0 and rng.random() < 0.7:
                kps += [0, 0, 0]  # placeholder, as gst-pose-eval writes unfound parts
            else:
                cx = gx if gv else a["bbox"][0] + a["bbox"][2] / 2
                cy = gy if gv else a["bbox"][1] + a["bbox"][3] / 2
                noise = scale * rng.choice([0.01, 0.05, 0.15, 0.4])
                kps += [cx + rng.gauss(0, noise), cy + rng.gauss(0, noise), rng.random()]
        score = round(rng.random(), 1) if tie_scores else rng.random()
        results.append({"image_id": a["image_id"], "category_id": 1, "keypoints": kps,
                        "score": score})
    for im in ds["images"]:
        for _ in range(rng.randint(0, extra_per_image)):
            x, y = rng.uniform(0, im["width"]), rng.uniform(0, im["height"])
            kps = []
            for _k in range(17):
                kps += [x + rng.uniform(-40, 40), y + rng.uniform(-60, 60), rng.random()]
            score = round(rng.random(), 1) if tie_scores else rng.random() * 0.5
            results.append({"image_id": im["id"], "category_id": 1, "keypoints": kps,
                            "score": score})
    return results


class CrossCheck(unittest.TestCase):
    def compare(self, ds, results, label):
        with tempfile.TemporaryDirectory() as tmp:
            ann_path = os.path.join(tmp, "annotations.json")
            res_path = os.path.join(tmp, "results.json")
            with open(ann_path, "w") as f:
                json.dump(ds, f)
            with open(res_path, "w") as f:
                json.dump(results, f)
            out = subprocess.run([STATS, ann_path, res_path], capture_output=True, text=True,
                                 timeout=120)
            self.assertEqual(out.returncode, 0, "%s: coco-eval-stats failed: %s" %
                             (label, out.stderr))
            cpp = [float(v) for v in out.stdout.split()]
            py = reference.evaluate_files(ann_path, res_path)
        self.assertEqual(len(cpp), 10, label)
        for name, a, b in zip(NAMES, cpp, py):
            self.assertAlmostEqual(a, b, delta=1e-12,
                                   msg="%s: %s is %.17g in C++ and %.17g in the reference" %
                                   (label, name, a, b))
        return cpp

    def test_synthetic_sets(self):
        informative = 0
        for seed in range(40):
            rng = random.Random(seed)
            ds = synthetic_dataset(rng, rng.choice([1, 3, 8, 20]))
            results = perturbed_results(rng, ds, extra_per_image=rng.choice([0, 3, 25]),
                                        tie_scores=seed % 3 == 0)
            stats = self.compare(ds, results, "synthetic seed %d" % seed)
            if 0.0 < stats[0] < 1.0:
                informative += 1
        # The cases must exercise the metric, not only its -1 / 0 corners.
        self.assertGreater(informative, 20)

    def test_no_results(self):
        rng = random.Random(99)
        ds = synthetic_dataset(rng, 5)
        stats = self.compare(ds, [], "no results")
        self.assertIn(stats[0], (0.0, -1.0))

    def test_shared_annotation_files(self):
        if not SHARED_EVAL or not os.path.isdir(SHARED_EVAL):
            self.skipTest("no shared evaluation sets at %s" % SHARED_EVAL)
        sets = sorted(d for d in os.listdir(SHARED_EVAL)
                      if os.path.isfile(os.path.join(SHARED_EVAL, d, "annotations.json")))
        self.assertTrue(sets)
        for name in sets:
            with open(os.path.join(SHARED_EVAL, name, "annotations.json")) as f:
                ds = json.load(f)
            for seed in range(3):
                rng = random.Random(seed)
                self.compare(ds, perturbed_results(rng, ds, tie_scores=seed == 2),
                             "%s seed %d" % (name, seed))


if __name__ == "__main__":
    STATS = sys.argv[1]
    SHARED_EVAL = sys.argv[2] if len(sys.argv) > 2 else None
    unittest.main(argv=[sys.argv[0], "-v"])
