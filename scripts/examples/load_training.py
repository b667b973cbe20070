#!/usr/bin/env python3
"""Reads one rectified pair of an `evgrid export-training` folder with numpy alone.

  scripts/examples/load_training.py EXPORT_DIR [PAIR [VIEW]]

Loads im0.png, im1.png, disp0.pfm (Middlebury/SceneFlow PFM), depth0_mm.png (16-bit, ROS REP
118), instance0.png (16-bit instance ids, named in the export's README) and calib.txt, prints
their shapes and, at a few pixels, the disparity next to f * B / Z computed from the
millimetre depth PNG and the object the pixel sees. PNG decoding uses the standard library's
zlib.
"""
import os
import struct
import sys
import zlib

import numpy as np


def read_pfm(path):
    """Float PFM -> (H, W) array, top row first; +inf where no value."""
    with open(path, 'rb') as f:
        magic = f.readline().strip()
        if magic not in (b'Pf', b'PF'):
            raise ValueError(f'{path}: not a PFM file')
        width, height = map(int, f.readline().split())
        scale = float(f.readline())
        dtype = '<f4' if scale < 0 else '>f4'  # negative scale: little-endian
        channels = 1 if magic == b'Pf' else 3
        data = np.fromfile(f, dtype=dtype, count=width * height * channels)
    shape = (height, width) if channels == 1 else (height, width, 3)
    return np.flipud(data.reshape(shape)).astype(np.float32)  # rows are stored bottom-up


def _unfilter(raw, height, stride, bpp):
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    pos = 0
    for y in range(height):
        ftype = raw[pos]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=pos + 1).astype(np.int32)
        pos += 1 + stride
        if ftype == 0:
            cur = line
        elif ftype == 2:
            cur = (line + prev) & 0xFF
        else:
            cur = line.copy()
            for x in range(stride):
                a = cur[x - bpp] if x >= bpp else 0
                b = prev[x]
                if ftype == 1:
                    pred = a
                elif ftype == 3:
                    pred = (a + b) >> 1
                else:  # Paeth
                    c = prev[x - bpp] if x >= bpp else 0
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (cur[x] + pred) & 0xFF
        out[y] = cur
        prev = cur
    return out


def read_png(path):
    """8- or 16-bit grey/RGB/RGBA PNG (no interlace) -> (H, W[, C]) uint8 or uint16 array."""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError(f'{path}: not a PNG file')
    pos, idat = 8, b''
    while pos < len(data):
        length, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b'IHDR':
            width, height, depth, colour, _, _, interlace = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat += body
        pos += 12 + length
    if interlace:
        raise ValueError(f'{path}: interlaced PNG not supported')
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    bpp = channels * depth // 8
    rows = _unfilter(zlib.decompress(idat), height, width * bpp, bpp)
    if depth == 16:
        img = rows.view('>u2').astype(np.uint16)  # PNG stores 16-bit samples big-endian
    else:
        img = rows
    img = img.reshape(height, width, channels)
    return img[:, :, 0] if channels == 1 else img


def read_calib(path):
    """Middlebury calib.txt -> dict; cam0/cam1 as 3 x 3 arrays, the rest as numbers."""
    calib = {}
    with open(path) as f:
        for line in f:
            if '=' not in line:
                continue
            key, value = line.strip().split('=', 1)
            if value.startswith('['):
                rows = value.strip('[]').split(';')
                calib[key] = np.array([[float(x) for x in r.split()] for r in rows])
            else:
                calib[key] = float(value)
    return calib


def read_instance_names(readme_path):
    """The README's 'INSTANCE IDS' list: id -> scene object name (0 = nothing hit)."""
    names, inside = {0: '(nothing)'}, False
    with open(readme_path) as f:
        for line in f:
            if line.startswith('INSTANCE IDS'):
                inside = True
            elif inside and line.startswith('  '):
                key, name = line.split(None, 1)
                names[int(key)] = name.strip()
            elif inside:
                break
    return names


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    pairs = sorted(os.listdir(os.path.join(root, 'stereo')))
    pair = sys.argv[2] if len(sys.argv) > 2 else pairs[0]
    views = sorted(os.listdir(os.path.join(root, 'stereo', pair)))
    view = sys.argv[3] if len(sys.argv) > 3 else views[0]
    d = os.path.join(root, 'stereo', pair, view)
    im0, im1 = read_png(os.path.join(d, 'im0.png')), read_png(os.path.join(d, 'im1.png'))
    disp = read_pfm(os.path.join(d, 'disp0.pfm'))
    depth_mm = read_png(os.path.join(d, 'depth0_mm.png'))
    calib = read_calib(os.path.join(d, 'calib.txt'))
    instance_path = os.path.join(d, 'instance0.png')
    instance = read_png(instance_path) if os.path.exists(instance_path) else None
    names = read_instance_names(os.path.join(root, 'README'))
    f, baseline_m, doffs = calib['cam0'][0, 0], calib['baseline'] / 1000.0, calib['doffs']
    print(f'pair {pair}, view {view} of {len(views)} views; pairs: {", ".join(pairs)}')
    print(f'im0 {im0.shape} {im0.dtype}, im1 {im1.shape} {im1.dtype}, '
          f'disp0 {disp.shape} {disp.dtype}, depth0_mm {depth_mm.shape} {depth_mm.dtype}')
    if instance is not None:
        ids = np.unique(instance)
        print(f'instance0 {instance.shape} {instance.dtype}: {len(ids[ids > 0])} objects in view, '
              f'{len(names) - 1} in the world')
    else:
        print('instance0.png: not in this export (a schema 1 data set)')
    print(f'calib: f = {f:.3f} px, cx = {calib["cam0"][0, 2]:.3f}, cy = {calib["cam0"][1, 2]:.3f}, '
          f'baseline = {calib["baseline"]:.3f} mm, doffs = {doffs:g}, '
          f'{int(calib["width"])} x {int(calib["height"])}, ndisp = {int(calib["ndisp"])}')
    valid = np.isfinite(disp)
    print(f'disparity has a value at {valid.mean() * 100:.1f}% of pixels '
          f'(+inf elsewhere), range {disp[valid].min():.3f} .. {disp[valid].max():.3f} px')
    both = valid & (depth_mm > 0)
    ys, xs = np.nonzero(both)
    picks = np.linspace(0, len(ys) - 1, 6).astype(int) if len(ys) else []
    print('   x    y   disp0.pfm [px]   Z [mm]   f*B/Z [px]   difference [px]   object')
    for i in picks:
        y, x = ys[i], xs[i]
        z_m = depth_mm[y, x] / 1000.0
        fbz = f * baseline_m / z_m - doffs
        obj = names.get(int(instance[y, x]), '?') if instance is not None else '-'
        print(f'{x:4d} {y:4d}   {disp[y, x]:14.4f}   {depth_mm[y, x]:6d}   {fbz:10.4f}   '
              f'{disp[y, x] - fbz:+15.4f}   {obj}')
    z = depth_mm[both] / 1000.0
    diff = np.abs(disp[both] - (f * baseline_m / z - doffs))
    bound = f * baseline_m * 0.0005 / z ** 2  # half a millimetre of depth rounding
    print(f'all {both.sum()} pixels with both: max |disp - f*B/Z| = {diff.max():.4f} px; '
          f'within the 0.5 mm rounding of the PNG everywhere: {bool((diff <= bound + 1e-4).all())}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
