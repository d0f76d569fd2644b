"""Installs the add-on from its zip (as Preferences > Add-ons > Install does), enables it
and runs the operator once on a cube: the bundled compiled module loads in Blender.

  BLENDER_USER_SCRIPTS=DIR blender -b --factory-startup --python-exit-code 1 \
      --python blender/tests/install_zip.py -- isubd_blender.zip"""

import sys

import addon_utils
import bpy

zip_path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
addon_utils.enable("isubd_blender", default_set=True)
module = sys.modules["isubd_blender"]
assert module.isubd.__file__.startswith(bpy.utils.user_resource('SCRIPTS')), \
    module.isubd.__file__
bpy.ops.mesh.primitive_cube_add()  # beside the factory scene's cube: named Cube.001
cube = bpy.context.active_object
assert bpy.ops.object.isubd_subdivide(levels=2, live=False) == {'FINISHED'}
refined = bpy.data.objects[cube.name + ".isubd"]
assert len(refined.data.vertices) == 98 and len(refined.data.polygons) == 96
print("installed from the zip:", module.isubd.__file__)
