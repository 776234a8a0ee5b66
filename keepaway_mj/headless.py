"""Picks MuJoCo's OpenGL backend on a machine without a display, before mujoco is imported.

MuJoCo reads `MUJOCO_GL` once, when it is imported, and its default (GLFW) needs a display.
Without one we take EGL if its library loads and finds a device (a GPU, or Mesa's software
renderer), else OSMesa if its library loads, else "disable": simulation needs no OpenGL, and
rendering then raises an error saying what to install (`views.frames`).  A `MUJOCO_GL` the
user set is left alone.
"""

import ctypes
import os
import sys

EGL_LIBRARIES = ("libEGL.so.1", "libEGL.so")
OSMESA_LIBRARIES = ("libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so")
MAX_DEVICES = 8


def _load(names):
  for name in names:
    try:
      return ctypes.CDLL(name)
    except OSError:
      continue
  return None


def egl_devices() -> int:
  """How many EGL devices this machine's libEGL offers (0 without the library or the
  device extension MuJoCo's EGL backend uses)."""
  egl = _load(EGL_LIBRARIES)
  if egl is None:
    return 0
  egl.eglGetProcAddress.restype = ctypes.c_void_p
  egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
  address = egl.eglGetProcAddress(b"eglQueryDevicesEXT")
  if not address:
    return 0
  query = ctypes.CFUNCTYPE(ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p),
                           ctypes.POINTER(ctypes.c_int))(address)
  devices, count = (ctypes.c_void_p * MAX_DEVICES)(), ctypes.c_int(0)
  return count.value if query(MAX_DEVICES, devices, ctypes.byref(count)) else 0


def backend() -> str:
  """The MUJOCO_GL value for this machine without a display."""
  if egl_devices():
    return "egl"
  if _load(OSMESA_LIBRARIES) is not None:
    return "osmesa"
  return "disable"


def choose() -> None:
  """Sets MUJOCO_GL for a machine with no display, unless it is set or mujoco is imported."""
  if os.environ.get("MUJOCO_GL") or "mujoco" in sys.modules or not sys.platform.startswith(
      "linux") or os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
    return
  os.environ["MUJOCO_GL"] = backend()
