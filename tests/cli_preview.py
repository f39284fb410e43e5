#!/usr/bin/env python3
"""The preview window end to end (docs/preview.md), on a virtual X display
(Debian's xvfb: the script runs itself again under xvfb-run). xdotool sends
the keys and the mouse, xwd takes the screenshots; what the window shows is
compared, pixel for pixel, with the program's own render of the same camera
(`sewerrt SCENE OPTIONS -o FILE.png`, read back by OpenCV), and the files
it saves with the program's. The camera each key should make is derived
here by hand (the orbit's rotation, the fov step) and checked against the
options the preview prints for its view.

Usage: SEWERRT_BIN=build/sewerrt /usr/bin/python3 tests/cli_preview.py [CASE...]
(every case when none is named). Prints "ok NAME" or "FAIL NAME: why" a case, "N passed, N failed" last;
exits 1 when any failed."""
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

import cv2
import numpy as np

BIN = os.path.abspath(os.environ.get('SEWERRT_BIN', 'build/sewerrt'))
SCENE = os.path.abspath('scenes/thesis.json')
W, H = 160, 120
SIZE = ['--width', str(W), '--height', str(H), '--threads', '2']
# Under ASan: what libdbus keeps at exit in every SDL program is not this
# one's leak (tests/lsan-sdl.supp says why).
os.environ['LSAN_OPTIONS'] = ':'.join(
    filter(None, [os.environ.get('LSAN_OPTIONS'),
                  'suppressions=' + os.path.abspath('tests/lsan-sdl.supp'),
                  'print_suppressions=0']))
# Sanitizer builds run 3 to 20 times slower: the waits are long, the
# renders small, so a passing run takes seconds.
TIMEOUT = 60


def read_xwd(data):
    """An XWD screenshot (X11's XWDFileHeader, big-endian CARD32 fields,
    then the window's name, the colormap's 12-byte entries and the rows)
    as an H x W x 3 RGB array."""
    (header_size, _version, pixmap_format, _depth, width, height, _xoffset, byte_order,
     _unit, _bit_order, _pad, bits_per_pixel, bytes_per_line, _visual_class,
     red_mask, green_mask, blue_mask, _bits_rgb, _entries, ncolors) = \
        struct.unpack('>20I', data[:80])
    assert pixmap_format == 2 and bits_per_pixel == 32, 'a ZPixmap of 32-bit pixels'
    offset = header_size + 12 * ncolors
    rows = np.frombuffer(data, np.uint8, bytes_per_line * height, offset)
    rows = rows.reshape(height, bytes_per_line)[:, :4 * width].copy()
    pixels = rows.view('<u4' if byte_order == 0 else '>u4').reshape(height, width)

    def channel(mask):
        shift = (mask & -mask).bit_length() - 1
        return ((pixels & mask) >> shift).astype(np.uint8)
    return np.dstack([channel(red_mask), channel(green_mask), channel(blue_mask)])


def read_png(path):
    """RGB of a PNG (a grey one as three equal channels), as OpenCV reads it."""
    img = cv2.imread(path, cv2.IMREAD_UNCHANGED)
    assert img is not None, 'OpenCV cannot read ' + path
    if img.ndim == 2:
        return np.dstack([img, img, img])
    return img[:, :, ::-1]


def upscale(img, factor):
    """Nearest neighbour: each pixel a factor x factor block."""
    return np.repeat(np.repeat(img, factor, axis=0), factor, axis=1)


class Failed(Exception):
    pass


def check(cond, why):
    if not cond:
        raise Failed(why)


def render(tmp, name, options, extra=()):
    """The program's render of the scene with these camera options."""
    png = os.path.join(tmp, name + '.png')
    cmd = [BIN, SCENE, '--quiet'] + SIZE + list(options) + ['-o', png] + list(extra)
    out = subprocess.run(cmd, capture_output=True, text=True)
    check(out.returncode == 0, 'the program failed: %s: %s' % (' '.join(cmd), out.stderr))
    return png


class Window:
    """The preview running, its stdout in a file the test waits on."""

    def __init__(self, tmp, args):
        self.out_path = os.path.join(tmp, 'preview-%d.out' % time.monotonic_ns())
        self.out = open(self.out_path, 'w')
        self.err = open(self.out_path + '.err', 'w')
        self.proc = subprocess.Popen([BIN, 'view', SCENE] + SIZE + args, stdout=self.out,
                                     stderr=self.err)
        self.wait_for(r'^preview: view 1: pass 1 of')
        found = subprocess.run(['xdotool', 'search', '--sync', '--pid', str(self.proc.pid)],
                               capture_output=True, text=True, timeout=TIMEOUT).stdout.split()
        check(found, 'no window of the preview\'s process')
        self.wid = found[-1]

    def text(self):
        with open(self.out_path) as f:
            return f.read()

    def stderr(self):
        with open(self.out_path + '.err') as f:
            return f.read()

    def wait_for(self, pattern, count=1):
        """Until pattern matches count lines; the last one's match."""
        end = time.monotonic() + TIMEOUT
        while time.monotonic() < end:
            found = [m for m in (re.search(pattern, line) for line in self.text().splitlines())
                     if m]
            if len(found) >= count:
                return found[count - 1]
            check(self.proc.poll() is None, 'the preview exited (%s): %s' %
                  (self.proc.returncode, self.stderr()))
            time.sleep(0.02)
        raise Failed('no line %r in: %s' % (pattern, self.text()[-2000:]))

    def key(self, *keys):
        subprocess.run(['xdotool', 'windowfocus', '--sync', self.wid, 'key', '--delay', '30']
                       + list(keys), check=True, timeout=TIMEOUT)

    def xdotool(self, *args):
        subprocess.run(['xdotool'] + list(args), check=True, timeout=TIMEOUT)

    def title(self):
        return subprocess.run(['xdotool', 'getwindowname', self.wid], capture_output=True,
                              text=True, timeout=TIMEOUT).stdout.strip()

    def shot(self):
        data = subprocess.run(['xwd', '-silent', '-id', self.wid], capture_output=True,
                              check=True, timeout=TIMEOUT).stdout
        return read_xwd(data)

    def shows(self, want, why):
        """The window shows want, exactly: the frame is drawn before its
        line is printed, but the X server may show it a moment later."""
        end = time.monotonic() + 3
        while True:
            got = self.shot()
            if got.shape == want.shape and np.array_equal(got, want):
                return got
            if time.monotonic() > end:
                diff = (np.abs(got.astype(int) - want).max()
                        if got.shape == want.shape else got.shape)
                raise Failed('%s: the window differs (largest difference %s)' % (why, diff))
            time.sleep(0.05)

    def close(self):
        if self.proc.poll() is None:
            self.key('Escape')
        try:
            rc = self.proc.wait(TIMEOUT)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise Failed('Escape did not close the window')
        self.out.close()
        self.err.close()
        # a non-zero status says why: the program's last words
        check(rc == 0, 'exit status %d: %s' % (rc, self.stderr()[-1500:]))
        return rc


def options_of(line):
    """The options of a 'view N complete in T s: OPTIONS' line."""
    return line.split(': ', 2)[2].split()


def option(opts, name):
    return opts[opts.index(name) + 1]


def vec(text):
    return [float(v) for v in text.split(',')]


def orbit(position, look_at, up, yaw_deg):
    """The position turned by yaw about the up vector through look_at
    (right-handed: positive takes the camera to its right), written out as
    the rotation about a unit axis."""
    k = np.array(up) / np.linalg.norm(up)
    v = np.array(position) - np.array(look_at)
    a = math.radians(yaw_deg)
    turned = (v * math.cos(a) + np.cross(k, v) * math.sin(a) +
              k * np.dot(k, v) * (1 - math.cos(a)))
    return list(np.array(look_at) + turned)


def same_bytes(a, b):
    with open(a, 'rb') as fa, open(b, 'rb') as fb:
        return fa.read() == fb.read()


def close_to(a, b, tol=1e-9):
    return len(a) == len(b) and all(abs(x - y) <= tol * (1 + abs(y)) for x, y in zip(a, b))


def no_display(tmp):
    env = {k: v for k, v in os.environ.items()
           if k not in ('DISPLAY', 'WAYLAND_DISPLAY', 'SDL_VIDEODRIVER')}
    out = subprocess.run([BIN, 'view', SCENE] + SIZE, capture_output=True, text=True, env=env,
                         timeout=TIMEOUT)
    check(out.returncode == 1, 'exit status %d, wanted 1' % out.returncode)
    lines = out.stderr.splitlines()
    check(len(lines) == 1, 'stderr has %d lines, wanted 1: %s' % (len(lines), out.stderr))
    # the program's words, then SDL's reason (SDL_GetError), then why
    check(re.match(r'^sewerrt: view: cannot open a window: .*not available .*DISPLAY',
                   lines[0]), 'not the message wanted: ' + lines[0])
    check(out.stdout == '', 'stdout: ' + out.stdout)


def bad_usage(tmp):
    for args, status, says in (
            (['--aov', 'depth:x.png'], 2, "sewerrt: view: --aov: not for the preview window"),
            (['--camera-file', 'x.json'], 2, 'sewerrt: view: --camera-file: not for'),
            (['-o', os.path.join(tmp, 'missing')], 1, "is not a folder")):
        out = subprocess.run([BIN, 'view', SCENE] + args, capture_output=True, text=True,
                             timeout=TIMEOUT)
        check(out.returncode == status and out.stderr.count('\n') == 1 and
              says in out.stderr, '%s: status %d, stderr %r' % (args, out.returncode,
                                                               out.stderr))
    # --preview is the verb's other name
    out = subprocess.run([BIN, SCENE, '--preview', '--depth16', 'x.png'], capture_output=True,
                         text=True, timeout=TIMEOUT)
    check(out.returncode == 2 and 'view: --depth16: not for' in out.stderr, out.stderr)


def passes_then_keys(tmp):
    saves = os.path.join(tmp, 'saves')
    os.mkdir(saves)
    win = Window(tmp, ['-o', saves])
    try:
        # 1. the first view: coarse passes first, then the full image,
        # which the window shows 1:1, as the program renders it
        first = win.wait_for(r'^preview: view 1 complete in .* s: (.*)').group(0)
        sizes = re.findall(r'^preview: view 1: pass (\d) of 4 shown \((\d+) x (\d+)',
                           win.text(), re.M)
        check(sizes == [('1', '20', '15'), ('2', '40', '30'), ('3', '80', '60'),
                        ('4', '160', '120')], 'passes: %s' % sizes)
        opts = options_of(first)
        check(opts[:2] == ['--camera', 'pinhole'] and option(opts, '--fov') == '48', first)
        full = read_png(render(tmp, 'view1', opts))
        check(np.array_equal(read_png(render(tmp, 'scene', [])), full),
              'the options printed are not the scene\'s camera')
        win.shows(full, 'view 1')
        check(re.search(r'^sewerrt: pinhole, fov 48 \| colour \| done in', win.title()),
              'title: ' + win.title())

        # 2. paused, one step at a time: Left asks for view 2 (the orbit 5
        # degrees to the camera's left); each step shows one more pass,
        # scaled up, then in the full pass one more tile
        win.key('space', 'Left')
        win.wait_for(r'^preview: paused at view 2, pass 1 of 4$')
        win.shows(full, 'paused before view 2 began')
        coarse = []
        for k in (1, 2, 3):
            win.key('period')
            win.wait_for(r'^preview: paused at view 2, pass %d of 4$' % (k + 1))
            coarse.append(win.shot())
        steps = []
        for t in (1, 2):
            win.key('period')
            win.wait_for(r'^preview: paused at view 2, pass 4 of 4, tile %d of 6$' % t)
            steps.append(win.shot())
        check('paused at pass 4 of 4' in win.title(), 'title: ' + win.title())
        win.key('space')
        second = win.wait_for(r'^preview: view 2 complete in .* s: (.*)').group(0)
        opts = options_of(second)
        want = orbit([0, 7, 16], [0, 0, 1], [0, 1, 0], -5)
        check(close_to(vec(option(opts, '--position')), want) and
              option(opts, '--look-at') == '0,0,1', 'orbit: %s, wanted %s' % (second, want))
        full2 = win.shows(read_png(render(tmp, 'view2', opts)), 'view 2')
        for k, (scale, shot) in enumerate(zip((8, 4, 2), coarse)):
            small = read_png(render(tmp, 'view2-pass%d' % (k + 1), opts,
                                    ['--width', str(W // scale), '--height', str(H // scale)]))
            check(np.array_equal(shot, upscale(small, scale)),
                  'pass %d is not the %d x %d render scaled up' % (k + 1, W // scale,
                                                                  H // scale))
        # the full pass over the half-size one, tile by tile (64 x 64,
        # 3 x 2 of them): each tile is the one or the other, and as many
        # are new as tiles were reported
        half = upscale(read_png(render(tmp, 'view2-half', opts, ['--width', str(W // 2),
                                                                 '--height', str(H // 2)])),
                       2)
        for t, shot in enumerate(steps):
            new = 0
            for ty in range(0, H, 64):
                for tx in range(0, W, 64):
                    cut = (slice(ty, ty + 64), slice(tx, tx + 64))
                    check(not np.array_equal(half[cut], full2[cut]), 'a tile that cannot tell')
                    is_new = np.array_equal(shot[cut], full2[cut])
                    check(is_new or np.array_equal(shot[cut], half[cut]),
                          'tile (%d, %d) after step %d is neither pass' % (tx, ty, t + 1))
                    new += is_new
            check(new == t + 1, '%d new tiles after %d reported' % (new, t + 1))

        # 3. keys: the next model (the fisheye), its next law
        # (equidistant), a field 5 degrees wider than its 180, and the
        # depth pass, two passes on from colour
        win.key('m', 'l', 'bracketright', 'p', 'p')
        done = win.wait_for(r'^preview: view 5 complete in .* s: (.*)').group(0)
        win.wait_for(r'^preview: showing depth$')
        opts = options_of(done)
        check(opts[:2] == ['--camera', 'fisheye'] and option(opts, '--law') == 'equidistant'
              and option(opts, '--fov') == '185', done)
        check(close_to(vec(option(opts, '--position')), want), done)
        by_hand = ['--camera', 'fisheye', '--law', 'equidistant', '--fov', '185',
                   '--position', option(opts, '--position'), '--look-at', '0,0,1']
        depth_png = os.path.join(tmp, 'view5-depth.png')
        camera_json = os.path.join(tmp, 'view5.json')
        colour = read_png(render(tmp, 'view5', by_hand, ['--aov', 'depth:' + depth_png,
                                                         '--camera-file', camera_json]))
        check(np.array_equal(colour, read_png(render(tmp, 'view5-printed', opts))),
              'the options printed give another image')
        depth = read_png(depth_png)
        win.shows(depth, 'the depth pass of the fisheye')
        check(re.search(r'^sewerrt: fisheye equidistant, fov 185 \| depth \| done', win.title()),
              'title: ' + win.title())

        # 4. saves: the pass shown and the camera file, as the program
        # writes them
        win.key('ctrl+s')
        line = win.wait_for(r'^preview: saved (\S+) and (\S+)$')
        check(line.group(1) == os.path.join(saves, 'sewerrt-view-0001-depth.png') and
              line.group(2) == os.path.join(saves, 'sewerrt-view-0001.json'), line.group(0))
        check(np.array_equal(read_png(line.group(1)), depth), 'the saved depth differs')
        with open(line.group(2)) as a, open(camera_json) as b:
            check(json.load(a) == json.load(b), 'the saved camera file differs')
        # the same bytes, as the program's own writers wrote both
        check(same_bytes(line.group(1), depth_png) and same_bytes(line.group(2), camera_json),
              'the saved files are not byte for byte the program\'s')
        win.key('shift+p', 'shift+p', 'F12')
        line = win.wait_for(r'^preview: saved (\S+) and (\S+)$', 2)
        check(line.group(1).endswith('sewerrt-view-0002.png'), line.group(0))
        check(np.array_equal(read_png(line.group(1)), colour), 'the saved colour differs')
        check(same_bytes(line.group(1), os.path.join(tmp, 'view5.png')), 'saved colour bytes')
        win.shows(colour, 'back to colour')

        # 5. the mouse: a left drag 20 pixels to the right turns the
        # camera 0.3 degrees a pixel to its left, the scene following
        win.xdotool('mousemove', '--window', win.wid, '40', '60', 'mousedown', '1')
        win.xdotool('mousemove', '--window', win.wid, '60', '60', 'mouseup', '1')
        # (one motion event, or a few: the last view has the whole turn)
        win.wait_for(r'^preview: view 6 complete')
        time.sleep(0.5)
        line = [x for x in win.text().splitlines() if ' complete in ' in x][-1]
        turned = orbit(vec(option(opts, '--position')), [0, 0, 1], [0, 1, 0], -6)
        check(close_to(vec(option(options_of(line), '--position')), turned),
              'drag: %s, wanted %s' % (line, turned))
        win.close()
        check(win.stderr() == '', 'stderr: ' + win.stderr())
    finally:
        if win.proc.poll() is None:
            win.proc.kill()


def registry_models():
    """The camera models in the registry's order, as --help lists them."""
    text = subprocess.run([BIN, '--help'], capture_output=True, text=True,
                          timeout=TIMEOUT).stdout
    block = text.split('  Models:\n', 1)[1].split('  Model options', 1)[0]
    return re.findall(r'^    (\w+)', block, re.M)


def models_and_laws(tmp):
    # M through every model of the registry and back to the scene's; each
    # view as the program renders the options printed for it. Then the
    # fisheye's laws (L), with a field of 185 degrees the orthographic law
    # cannot reach: passed over, said.
    models = registry_models()
    check(len(models) >= 13 and models[1] == 'pinhole', 'models: %s' % models)
    order = models[2:] + models[:2]
    win = Window(tmp, [])
    try:
        win.wait_for(r'^preview: view 1 complete')
        for k, model in enumerate(order + ['plain']):
            win.key('shift+m' if k == len(order) else 'm')
            line = win.wait_for(r'^preview: view %d complete in .* s: (.*)' % (k + 2)).group(0)
            opts = options_of(line)
            check(opts[:2] == ['--camera', model], 'after %d: %s' % (k + 1, line))
            win.shows(read_png(render(tmp, 'model-' + model, opts)), model)
        # the pinhole viewed plain frames what the pinhole framed (--camera
        # plain does the same); the pinhole, made again from the plain
        # camera of defaults, has its own default field, 60 degrees
        check(option(options_of(line), '--real-width') != '2', line)
        previous = win.wait_for(r'^preview: view %d complete in .* s: (.*)' % (len(order) + 1))
        check(option(options_of(previous.group(0)), '--fov') == '60', previous.group(0))
        win.key('m', 'm')  # plain, pinhole, then the fisheye: orthographic, 180 degrees
        views = len(order) + 4
        win.wait_for(r'^preview: view %d complete' % views)
        # wider than 180 degrees: not with the orthographic law, said
        win.key('bracketright')
        end = time.monotonic() + TIMEOUT
        while 'fov 185' not in win.stderr() and time.monotonic() < end:
            time.sleep(0.02)
        check(re.search(r'^sewerrt: preview: fov 185: .*180', win.stderr(), re.M),
              'stderr: ' + win.stderr())
        laws = []
        for key in ('l', 'bracketright', 'l', 'l', 'l'):
            win.key(key)
            views += 1
            line = win.wait_for(r'^preview: view %d complete in .* s: (.*)' % views).group(0)
            opts = options_of(line)
            laws.append('%s %s' % (option(opts, '--law'), option(opts, '--fov')))
        # then on, past the orthographic law, back to the equidistant
        check(laws == ['equidistant 180', 'equidistant 185', 'equisolid 185',
                       'stereographic 185', 'equidistant 185'], 'laws: %s' % laws)
        win.shows(read_png(render(tmp, 'law', opts)), 'the last law')
        win.close()
        check(re.search(r'^sewerrt: preview: law orthographic: .*180', win.stderr(), re.M),
              'stderr: ' + win.stderr())
    finally:
        if win.proc.poll() is None:
            win.proc.kill()


def samples_and_cancel(tmp):
    # 640 x 128 (10 x 2 tiles) at 48 samples a pixel: the last pass takes
    # a while, after a full-size pass of one sample. A key during it
    # cancels it and starts the next view from its coarse pass: after as
    # long as the tiles in flight take, a fifth of the whole pass here at
    # most (two workers, 20 tiles), not after the rest of it. (Closing the
    # window also pays the process's exit, about 0.4 s under ASan, leak
    # check included: the pass must stay long beside it, and at 16 samples
    # it had become too fast for that, 0.75 s.)
    size = ['--width', '640', '--height', '128', '--samples', '48']
    win = Window(tmp, size)
    try:
        win.wait_for(r'^preview: view 1: pass 4 of 5 shown \(640 x 128, 1 sample a pixel\)$')
        start = time.monotonic()
        line = win.wait_for(r'^preview: view 1 complete in .* s: (.*)').group(0)
        whole = time.monotonic() - start
        check('pass 5 of 5 shown (640 x 128, 48 samples a pixel)' in win.text(), win.text())
        win.shows(read_png(render(tmp, 'samples48', options_of(line), size)), '48 samples')
        win.key('Right')
        win.wait_for(r'^preview: view 2: pass 4 of 5 shown')
        start = time.monotonic()
        win.key('Right')
        win.wait_for(r'^preview: view 3: pass 1 of 5 shown')
        latency = time.monotonic() - start
        if os.environ.get('SEWERRT_PREVIEW_TIMES'):
            print('  the last pass %.3f s; the next view began %.3f s after its key' %
                  (whole, latency))
        check(latency < whole / 2, 'view 3 began %.2f s after its key; the last pass takes '
              '%.2f s' % (latency, whole))
        win.wait_for(r'^preview: view 3: pass 4 of 5 shown')
        start = time.monotonic()
        win.close()
        check(time.monotonic() - start < whole / 2, 'Escape waited for the render')
        check('view 2 complete' not in win.text() and 'view 3 complete' not in win.text(),
              win.text())
    finally:
        if win.proc.poll() is None:
            win.proc.kill()


CASES = [no_display, bad_usage, passes_then_keys, models_and_laws, samples_and_cancel]


def main():
    if os.environ.get('SEWERRT_PREVIEW_XVFB') != '1':
        for tool in ('xvfb-run', 'xdotool', 'xwd'):
            if not shutil.which(tool):
                print('cli_preview: %s is missing (Debian: xvfb, xdotool, x11-apps)' % tool)
                return 1
        env = dict(os.environ, SEWERRT_PREVIEW_XVFB='1')
        return subprocess.run(['xvfb-run', '-a', '-s', '-screen 0 1024x768x24',
                               sys.executable] + sys.argv, env=env).returncode
    names = sys.argv[1:]
    unknown = [n for n in names if n not in [c.__name__ for c in CASES]]
    if unknown:
        print('cli_preview: no case %s (cases: %s)' % (', '.join(unknown),
                                                      ', '.join(c.__name__ for c in CASES)))
        return 1
    passed = failed = 0
    with tempfile.TemporaryDirectory(prefix='sewerrt-preview-') as tmp:
        for case in [c for c in CASES if not names or c.__name__ in names]:
            start = time.monotonic()
            try:
                case(tmp)
                print('ok preview/%s (%.1f s)' % (case.__name__, time.monotonic() - start))
                passed += 1
            except (Failed, AssertionError, subprocess.SubprocessError) as e:
                print('FAIL preview/%s: %s' % (case.__name__, e))
                failed += 1
    print('%d passed, %d failed' % (passed, failed))
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
