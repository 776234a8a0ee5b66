"""Pictures of the field from MuJoCo's renderer, and videos made of them.

`FieldCamera` renders a task's physics through one of the field model's cameras
("overhead" or "stand").  Rendering needs an OpenGL backend chosen before keepaway_mj
(or mujoco) is imported: `MUJOCO_GL=egl` (a GPU, or Mesa's EGL) or `MUJOCO_GL=osmesa`
(software).  Without one, `import keepaway_mj` picks `MUJOCO_GL=disable` on a machine
with no display, and `FieldCamera` raises a `RuntimeError` saying so.

`VideoRecorder` is a runner recorder that renders a frame every cycle into a
`video_file`: a .gif (Pillow, always there) or an .mp4 (the `video` extra: imageio
with imageio-ffmpeg).
"""

import contextlib
import os
import pathlib

import numpy as np

from keepaway_mj import field, params
from keepaway_mj.play.runner import Recorder

CAMERAS = ("overhead", "stand")
WIDTH, HEIGHT = 480, 480
FPS = round(1 / params.TIMING.cycle_s)        # a frame a cycle plays in real time
VIDEO_SUFFIXES = (".gif", ".mp4")
BALL_MARK = 0.25          # m: the radius of the sphere drawn at the ball


class FieldCamera:
  """Renders the field through a named camera of the model, as (height, width, 3) uint8 frames.

  The renderer starts at the first frame, so making a camera needs no OpenGL, and
  again for a reloaded task (a new model).
  """

  def __init__(self, camera: str = "overhead", width: int = WIDTH, height: int = HEIGHT):
    if camera not in CAMERAS:
      raise ValueError(f"camera must be one of {list(CAMERAS)}, got {camera!r}")
    self.camera, self.width, self.height = camera, width, height
    self._renderer, self._model = None, None

  def _start(self, model) -> None:
    import mujoco
    self.close()
    # Without multisampling (read when the context is made) and shadows a frame costs
    # about a sixth (23 against 146 ms of CPU with Mesa's software EGL); a top view
    # loses little.
    samples, model.vis.quality.offsamples = model.vis.quality.offsamples, 0
    try:
      self._renderer = mujoco.Renderer(model, self.height, self.width)
    except Exception as e:      # each backend fails its own way: AttributeError, FatalError, ...
      raise RuntimeError(
          f"no OpenGL renderer could start (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r}): "
          "set MUJOCO_GL=egl (GPU or Mesa EGL) or MUJOCO_GL=osmesa (software) before importing "
          f"keepaway_mj; the renderer said: {type(e).__name__}: {e}") from None
    finally:
      model.vis.quality.offsamples = samples
    self._model = model

  def __call__(self, physics) -> np.ndarray:
    import mujoco
    if physics.model.ptr is not self._model:
      self._start(physics.model.ptr)
    # The body poses are the step's start (mj_step computes them before it moves
    # anything) and the collisions move qpos after it: pose the bodies at qpos now.
    # This writes only derived poses, which the next step recomputes.
    mujoco.mj_kinematics(self._model, physics.data.ptr)
    mujoco.mj_camlight(self._model, physics.data.ptr)
    self._renderer.update_scene(physics.data.ptr, camera=self.camera)
    scene = self._renderer.scene
    scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
    if scene.ngeom < scene.maxgeom:
      # The ball (17 cm) is two pixels wide from above: mark it, for display only.
      x, y = physics.positions()[0]
      mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_SPHERE,
                          np.array([BALL_MARK, 0.0, 0.0]), np.array([x, y, BALL_MARK]),
                          np.eye(3).ravel(), np.array([1.0, 1.0, 1.0, 1.0], np.float32))
      scene.ngeom += 1
    return self._renderer.render()

  def close(self) -> None:
    if self._renderer is not None:
      self._renderer.close()
      self._renderer, self._model = None, None


class VideoRecorder(Recorder):
  """Hands one frame of the field to `write` after every cycle."""

  def __init__(self, write, camera: str = "overhead", width: int = WIDTH, height: int = HEIGHT):
    self.write, self.camera = write, FieldCamera(camera, width, height)

  def on_cycle(self, runner) -> None:
    self.write(self.camera(runner.env.physics))

  def close(self) -> None:
    self.camera.close()


def check_renderer() -> None:
  """Raises ValueError, saying which MUJOCO_GL to set, unless a renderer can start here."""
  import mujoco
  camera = FieldCamera()
  try:
    camera._start(mujoco.MjModel.from_xml_path(str(field.FIELD_XML)))
  except RuntimeError as e:
    raise ValueError(str(e)) from None
  finally:
    camera.close()


def check_video_path(path) -> None:
  """Raises ValueError unless `path` is a .gif or .mp4 file name we can write."""
  path = pathlib.Path(path)
  suffix = path.suffix.lower()
  if suffix not in VIDEO_SUFFIXES:
    raise ValueError(f"a video must be a {' or '.join(VIDEO_SUFFIXES)} file, got {str(path)!r}")
  if path.is_dir():
    raise ValueError(f"the video {str(path)!r} is a folder")
  if suffix == ".mp4":
    try:
      import imageio  # noqa: F401
      import imageio_ffmpeg  # noqa: F401
    except ImportError:
      raise ValueError("an .mp4 video needs imageio and imageio-ffmpeg (pip install "
                       "'keepaway-mj[video]'); a .gif needs nothing more") from None


@contextlib.contextmanager
def video_file(path, fps: int = FPS):
  """A function that adds a frame to the .gif or .mp4 `path`, written atomically at the end.

  An .mp4 streams its frames to ffmpeg; a .gif keeps them, each reduced to a
  256-colour palette, until the end (so keep GIFs short).
  """
  check_video_path(path)
  path = pathlib.Path(path)
  path.parent.mkdir(parents=True, exist_ok=True)
  # ffmpeg picks the format from the name, so the temporary file keeps the suffix.
  tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp{path.suffix.lower()}")
  try:
    if path.suffix.lower() == ".gif":
      from PIL import Image
      images = []
      yield lambda frame: images.append(Image.fromarray(np.asarray(frame)).quantize(256))
      if not images:
        raise ValueError("no frames to write")
      images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                     duration=round(1000 / fps), loop=0)
    else:
      import imageio.v2 as imageio
      with imageio.get_writer(tmp, fps=fps, macro_block_size=16) as writer:
        yield lambda frame: writer.append_data(np.asarray(frame))
    os.replace(tmp, path)
  finally:
    tmp.unlink(missing_ok=True)
