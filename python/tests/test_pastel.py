"""The Python package on PoCL (or whatever PASTEL_TEST_DEVICE names): arrays in and out, errors, threads."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import pastel

DEVICE = os.environ.get("PASTEL_TEST_DEVICE", "")


@pytest.fixture(scope="module")
def renderer():
    return pastel.Renderer(DEVICE)


@pytest.fixture
def rng():
    seed = int.from_bytes(os.urandom(4), "little")
    print(f"random inputs from seed {seed}")
    return np.random.default_rng(seed)


def photo(rng, height=48, width=64):
    """A gradient, a disc and seeded noise: something to draw."""
    y, x = np.mgrid[0:height, 0:width]
    disc = (x - width * 0.35) ** 2 + (y - height * 0.5) ** 2 < (0.22 * width) ** 2
    rgb = np.stack([np.where(disc, 200, 60 + 120 * x / width), 90 + 100 * y / height, np.where(disc, 50, 150)], -1)
    return np.clip(rgb + rng.integers(-12, 13, rgb.shape), 0, 255).astype(np.uint8)


def test_every_style_draws_an_rgb_array_of_the_photos_size(renderer, rng):
    image = photo(rng, 40 + int(rng.integers(0, 20)), 50 + int(rng.integers(0, 20)))
    for style in pastel.styles():
        drawing = renderer.render(image, style=style)
        assert drawing.shape == image.shape and drawing.dtype == np.uint8, style
        assert int(drawing.max()) - int(drawing.min()) > 40, style
        assert drawing.flags.c_contiguous and drawing.flags.owndata is False  # the library's buffer, not a copy


def test_dtypes_and_channel_layouts(renderer, rng):
    image = photo(rng)
    eight = renderer.render(image, style="charcoal")
    sixteen = renderer.render(image.astype(np.uint16) * 257, style="charcoal")
    floats = renderer.render(image.astype(np.float32) / 255, style="charcoal")
    assert sixteen.dtype == np.uint16 and floats.dtype == np.float32
    assert np.abs(sixteen / 65535.0 - eight / 255.0).max() <= 1 / 255
    assert np.abs(floats - eight / 255.0).max() <= 1 / 255
    rgba = np.concatenate([image, np.full(image.shape[:2] + (1,), 255, np.uint8)], -1)
    assert np.array_equal(renderer.render(rgba, style="charcoal"), eight)
    grey = image[:, :, 1].copy()
    assert renderer.render(grey, style="charcoal").shape == image.shape
    assert np.array_equal(renderer.render(grey[:, :, None], style="charcoal"), renderer.render(grey, style="charcoal"))


def test_non_contiguous_arrays_are_copied_and_draw_as_their_contiguous_copy(renderer, rng):
    wide = photo(rng, 48, 130)
    for view in (wide[:, ::2], wide[::-1], wide[:, :64], np.ascontiguousarray(wide.transpose(1, 0, 2)).transpose(1, 0, 2),
                 np.asfortranarray(wide)):
        assert np.array_equal(renderer.render(view, style="pencil"), renderer.render(np.ascontiguousarray(view), style="pencil"))
    read_only = wide.copy()
    read_only.setflags(write=False)
    assert renderer.render(read_only, style="pencil").shape == wide.shape
    # Another byte order, and strides that are no whole number of samples: read as the native, packed array.
    sixteen = wide.astype(np.uint16) * 257
    assert np.array_equal(renderer.render(sixteen.astype(">u2"), style="pencil"), renderer.render(sixteen, style="pencil"))
    odd = np.ndarray((20, 10, 3), np.uint16, buffer=np.zeros(20 * 65 + 8, np.uint8), strides=(65, 6, 2))
    assert np.array_equal(renderer.render(odd, style="pencil"), renderer.render(np.ascontiguousarray(odd), style="pencil"))


def test_flags_as_keywords_and_the_seed(renderer, rng):
    image = photo(rng)
    first = renderer.render(image, style="pencil", seed=5, lic_length=8, outline=0.9)
    assert np.array_equal(first, renderer.render(image, style="pencil", seed=5, lic_length=8, outline=0.9))
    assert not np.array_equal(first, renderer.render(image, style="pencil", seed=5, lic_length=20, outline=0.9))
    colored = renderer.render(image, style="colored-pencil", palette="artist-24", transparency=[0.3, 0.6], fit_gamut=True)
    assert colored.shape == image.shape
    assert not np.array_equal(renderer.render(image, seed=1), renderer.render(image, seed=2))


def test_a_second_call_compiles_nothing(rng):
    fresh = pastel.Renderer(DEVICE)
    fresh.render(photo(rng, 40, 52))
    built = fresh.programs_built
    assert built > 0
    fresh.render(photo(rng, 61, 83))
    assert fresh.programs_built == built
    assert '"stages"' in fresh.last_profile()
    assert fresh.device_name


@pytest.mark.parametrize("bad, says", [
    (np.zeros((40, 30, 3), np.int32), "dtype"),
    (np.zeros((40, 30, 3), np.float64), "dtype"),
    (np.zeros((40, 30, 2), np.uint8), "2 channels"),
    (np.zeros((40, 30, 5), np.uint8), "5 channels"),
    (np.zeros((0, 30, 3), np.uint8), "empty"),
    (np.zeros((40, 0), np.uint8), "empty"),
    (np.zeros(30, np.uint8), "1-dimensional"),
    (np.zeros((4, 4, 4, 3), np.uint8), "4-dimensional"),
    (np.full((8, 8, 3), np.nan, np.float32), "NaN"),
    (np.array([["a", "b"], ["c", "d"]]), "dtype"),
    (np.zeros((4, 4), object), "dtype"),
    (np.broadcast_to(np.zeros((1, 1, 3), np.uint8), (1 << 19, 1 << 19, 3)), "device memory"),
])
def test_bad_arrays_raise_one_line_invalid_arguments(renderer, bad, says):
    with pytest.raises(pastel.InvalidArgument) as raised:
        renderer.render(bad)
    assert says in str(raised.value) and "\n" not in str(raised.value)
    assert isinstance(raised.value, ValueError) and isinstance(raised.value, pastel.Error)


@pytest.mark.parametrize("arguments, says", [
    ({"style": "watercolour"}, "watercolour"),
    ({"preset": "no-such-preset"}, "no-such-preset"),
    ({"no_such_flag": 1}, "unknown setting 'no-such-flag'"),
    ({"length": "long"}, "length"),
    ({"length": 1e9}, "-l"),
    ({"darker": "maybe"}, "switch"),
    ({"palette": "artist-24"}, "--palette applies to colored-pencil"),
    ({"seed": -1}, "seed"),
    ({"seed": 2**32}, "seed"),
    ({"seed": 2.0}, "seed"),
    ({"help": True}, "unknown setting 'help'"),
    ({"lic_length": 3, "lic-length": 5}, "given twice"),
    ({"style": "colored-pencil", "transparency": [[0.3], [0.5]]}, "flat list"),
    ({"style": "pastel\nsecond line"}, "pastel\\nsecond line"),
    ({"style": "pastel\x00"}, "NUL"),
    ({"palette\x00": "x"}, "NUL"),
])
def test_bad_names_and_values_raise_invalid_arguments(renderer, rng, arguments, says):
    with pytest.raises(pastel.InvalidArgument) as raised:
        renderer.render(photo(rng, 16, 16), **arguments)
    assert says in str(raised.value) and "\n" not in str(raised.value)
    assert renderer.render(photo(rng, 16, 16)).shape == (16, 16, 3)  # the interpreter and renderer go on


def test_unknown_device_and_non_arrays():
    for device in ("no-such-device-anywhere", "99999999999999999999"):
        with pytest.raises(pastel.InvalidArgument):
            pastel.Renderer(device)
    for not_an_array in ("not an array", None, 5):
        with pytest.raises(TypeError) as raised:
            pastel.render(not_an_array)
        assert "\n" not in str(raised.value)


def test_numpy_scalars_and_arrays_as_values(renderer, rng):
    image = photo(rng, 24, 32)
    first = renderer.render(image, style="colored-pencil", seed=np.uint32(4), transparency=np.array([0.3, 0.6]),
                            fit_gamut=np.bool_(True))
    assert np.array_equal(first, renderer.render(image, style="colored-pencil", seed=4, transparency=[0.3, 0.6],
                                                 fit_gamut=True))


def test_a_child_forked_after_a_render_is_told_not_left_waiting(renderer, rng):
    image = photo(rng, 24, 32)
    renderer.render(image)
    reader, writer = os.pipe()
    child = os.fork()
    if child == 0:  # the child: report what rendering did, never return into pytest
        os.close(reader)
        try:
            pastel.Renderer(DEVICE).render(image)
            said = "rendered"
        except pastel.Error as error:
            said = str(error)
        except BaseException as error:  # noqa: B036 - anything else is reported too
            said = f"{type(error).__name__}: {error}"
        os.write(writer, said.encode())
        os._exit(0)
    os.close(writer)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and os.waitpid(child, os.WNOHANG) == (0, 0):
        time.sleep(0.05)
    else:
        if time.monotonic() >= deadline:
            os.kill(child, 9)
    with os.fdopen(reader) as said:
        message = said.read()
    assert "forked after it used OpenCL" in message and "spawn" in message, message


def test_the_gil_is_released_while_drawing(renderer, rng):
    image = photo(rng, 600, 800)
    renderer.render(image, style="pencil")  # compiled before the count
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    before = ticks
    start = time.perf_counter()
    renderer.render(image, style="pencil")
    seconds = time.perf_counter() - start
    during = ticks - before
    done.set()
    counter.join()
    # A render that held the GIL would leave the counter at most the tick it was in.
    assert seconds > 0.05 and during >= 10, (during, seconds)


def test_module_level_render_and_listings(rng):
    image = photo(rng)
    assert pastel.render(image, style="pencil", device=DEVICE or None).shape == image.shape
    assert {"pastel", "pencil", "pencil-classic", "charcoal", "colored-pencil"} == set(pastel.styles())
    names = {p["name"] for p in pastel.presets()}
    assert {"building", "pencil-drawn"} <= names
    assert any(p["name"] == "artist-24" and p["pencils"] == 24 for p in pastel.palettes())
    assert pastel.devices() and all(isinstance(d["index"], int) for d in pastel.devices())
    assert pastel.__version__ == "0.2.0"


def test_the_example_script_draws_the_sample_in_every_style(tmp_path):
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    run = subprocess.run([sys.executable, os.path.join(root, "examples", "python", "draw.py"),
                          os.path.join(root, "examples", "coffee.png"), str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    from PIL import Image  # pillow: installed with the tests (pyproject's "test" extra, ./bootstrap test)

    for style in pastel.styles():
        with Image.open(tmp_path / f"coffee-{style}.png") as drawing:
            assert drawing.size == (600, 400) and drawing.mode == "RGB"


def test_check_refuses_before_there_is_a_photo(renderer):
    renderer.check(640, 480, style="pencil", outline=0.5)
    with pytest.raises(pastel.InvalidArgument, match="device memory"):
        renderer.check(1 << 20, 1 << 20)
    with pytest.raises(pastel.InvalidArgument, match="--tau"):
        renderer.check(64, 48, tau=-3)


def test_renderer_places_stages_and_takes_a_memory_limit():
    # Two devices in a process of its own: stages placed on the second draw the same picture.
    code = (
        "import numpy as np, pastel\n"
        "photo = np.random.default_rng(3).integers(0, 256, (48, 64, 3), dtype=np.uint8)\n"
        "one = pastel.Renderer('0').render(photo, style='pencil', seed=4)\n"
        "placed = pastel.Renderer('0,1', place=['etf=1'])\n"
        "two = placed.render(photo, style='pencil', seed=4)\n"
        "print(np.array_equal(one, two), '\"device_index\": 1' in placed.last_profile())\n")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "POCL_DEVICES": "pthread pthread"})
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["True", "True"]

    with pytest.raises(pastel.InvalidArgument, match="200x150 pixels would need about"):
        pastel.Renderer(DEVICE, device_memory_limit_mib=1 / 16).check(200, 150)
    for place, says in ((["etf"], "--place takes STAGE=DEVICE"), ("etf=0", "list of STAGE=DEVICE strings"),
                        (None, "list of"), (5, "list of"), (b"etf=0", "list of"), ({"etf=0": 1}, "list of"),
                        ([["etf=0"]], "list of"), (["etf\x00=0"], "NUL"), (["etf=\udc80"], "surrogate")):
        with pytest.raises(pastel.InvalidArgument, match=says) as raised:
            pastel.Renderer(DEVICE, place=place)
        assert "\n" not in str(raised.value)
    for limit in (-1, float("nan"), float("inf"), 10**400):
        with pytest.raises(pastel.InvalidArgument, match="--device-memory-limit must be in"):
            pastel.Renderer(DEVICE, device_memory_limit_mib=limit)
    for limit in (True, "100", None, 1j, [1]):
        with pytest.raises(pastel.InvalidArgument, match="number of MiB"):
            pastel.Renderer(DEVICE, device_memory_limit_mib=limit)


def test_a_cold_render_compiles_beside_a_helper_interpreter(tmp_path):
    # Empty caches, in processes of their own: with the helper some programs are read back from the disk
    # cache (the helper compiled them), without it every one is compiled by the render; the same picture.
    if len(os.sched_getaffinity(0)) < 2:  # as the library counts them before it starts a helper
        pytest.skip("one core this process may run on: the render starts no helper")
    code = (
        "import json, numpy as np, pastel\n"
        "renderer = pastel.Renderer(%r)\n"
        "photo = np.random.default_rng(5).integers(0, 256, (48, 64, 3), dtype=np.uint8)\n"
        "np.save(%r, renderer.render(photo, style='pencil', seed=2))\n"
        "programs = json.loads(renderer.last_profile())['programs']\n"
        "print(programs['compiled'], programs['loaded'])\n")
    found = {}
    for helper in ("on", "off"):
        picture = str(tmp_path / f"{helper}.npy")
        environment = {**os.environ, "PASTEL_CACHE_DIR": str(tmp_path / helper / "pastel"),
                       "POCL_CACHE_DIR": str(tmp_path / helper / "pocl"), "PASTEL_BUILD_HELPER": helper}
        run = subprocess.run([sys.executable, "-c", code % (DEVICE, picture)], capture_output=True, text=True,
                             timeout=600, env=environment)
        assert run.returncode == 0, run.stderr
        found[helper] = [int(word) for word in run.stdout.split()]
    compiled, loaded = found["on"]
    assert compiled >= 1 and loaded >= 1, found
    assert found["off"][1] == 0 and found["off"][0] == compiled + loaded, found
    assert np.array_equal(np.load(tmp_path / "on.npy"), np.load(tmp_path / "off.npy"))


def test_the_helpers_entry_refuses_bad_arguments_in_one_line():
    from pastel import _pastel

    version, device = pastel.__version__, DEVICE or "0"
    for arguments, says in ((["--for-version"], "takes --for-version"),
                            (["--for-version", version, "--device", device, "-", "etf.cl|"], "takes --for-version"),
                            (["--for-version", version, "--device", "0\x00", "--", "etf.cl|"], "NUL"),
                            (["--for-version", version, "--device", device, "--", "etf.cl\x00|"], "NUL"),
                            (["--for-version", version, "--device", device, "--", "etf.cl|" + " -DA" * 10000 + " -D"],
                             "-DNAME or -DNAME=VALUE")):
        with pytest.raises(pastel.Error, match=says) as raised:
            _pastel._build_programs(arguments)
        assert "\n" not in str(raised.value)
    assert _pastel._build_programs(["--for-version", "0.0.1", "--device", "0", "--", "etf.cl|"]) == 0
