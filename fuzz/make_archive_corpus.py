#!/usr/bin/python3
"""Writes the committed seed inputs of the bag and zip fuzz targets (fuzz/corpus/bag, fuzz/corpus/zip)
from a tiny synthetic sequence made here (a few dozen events, IMU samples and poses, two 240x180
images; no recorded data): a bag by tests/io/make_bag.py (the ROS tooling, lz4), bags by es-convert
(uncompressed; lz4 with images), zips by python3's zipfile (deflated and stored), their entries
dated 1980-01-01 so that a rerun writes the same bytes.
  fuzz/make_archive_corpus.py ES_CONVERT [OUT_DIR]   (OUT_DIR default: fuzz/corpus)"""
import os
import random
import shutil
import subprocess
import sys
import tempfile
import zipfile

from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_BAG = os.path.join(HERE, "..", "tests", "io", "make_bag.py")


def write_sequence(seq, with_images):
    rng = random.Random(32)
    os.makedirs(seq)
    with open(os.path.join(seq, "events.txt"), "w") as f:
        for i in range(48):
            f.write(f"{i * 0.0005:.9f} {rng.randrange(240)} {rng.randrange(180)} {rng.randrange(2)}\n")
    with open(os.path.join(seq, "imu.txt"), "w") as f:
        for i in range(8):
            f.write(f"{i * 0.005:.6f} 0.1 0.2 9.81 0.01 0.02 {0.03 + 0.001 * i:.4f}\n")
    with open(os.path.join(seq, "groundtruth.txt"), "w") as f:
        for i in range(4):
            f.write(f"{i * 0.01:.4f} {0.01 * i:.3f} 0 0 0 0 0 1\n")
    with open(os.path.join(seq, "calib.txt"), "w") as f:
        f.write("199.09 198.83 132.19 110.71 -0.368 0.151 -0.0003 -0.0008 0.0\n")
    if with_images:
        os.makedirs(os.path.join(seq, "images"))
        with open(os.path.join(seq, "images.txt"), "w") as f:
            for i in range(2):
                name = f"images/frame_{i:08d}.png"
                Image.new("L", (240, 180), 40 + 80 * i).save(os.path.join(seq, name))
                f.write(f"{i * 0.01:.6f} {name}\n")


def write_zip(seq, path, compression):
    with zipfile.ZipFile(path, "w", compression) as z:
        for root, _, files in sorted(os.walk(seq)):
            for name in sorted(files):
                full = os.path.join(root, name)
                info = zipfile.ZipInfo(os.path.relpath(full, seq), date_time=(1980, 1, 1, 0, 0, 0))
                info.compress_type = compression
                with open(full, "rb") as f:
                    z.writestr(info, f.read())


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    es_convert = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) == 3 else os.path.join(HERE, "corpus")
    os.makedirs(os.path.join(out, "bag"), exist_ok=True)
    os.makedirs(os.path.join(out, "zip"), exist_ok=True)
    work = tempfile.mkdtemp()
    try:
        text, images = os.path.join(work, "text"), os.path.join(work, "images")
        write_sequence(text, False)
        write_sequence(images, True)
        subprocess.run([sys.executable, MAKE_BAG, text, os.path.join(out, "bag", "rosbag_lz4.bag"), "--compression", "lz4",
                        "--events-per-message", "16"], check=True)
        for seq, name, compression in ((text, "plain.bag", "none"), (images, "images_lz4.bag", "lz4")):
            subprocess.run([es_convert, seq, os.path.join(out, "bag", name), "--compression", compression,
                            "--event-message-ms", "5"], check=True, stdout=subprocess.DEVNULL)
        write_zip(images, os.path.join(out, "zip", "deflated.zip"), zipfile.ZIP_DEFLATED)
        write_zip(text, os.path.join(out, "zip", "stored.zip"), zipfile.ZIP_STORED)
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
