/* Shared by the libFuzzer harnesses (tests/fuzz/, docs/testing.md,
 * "Fuzzing"): the checks every failed call must pass, and the scene
 * harnesses' stand-in for mesh import. */
#ifndef SRT_FUZZ_COMMON_H
#define SRT_FUZZ_COMMON_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <sewerrt/sewerrt.h>

/* Stops the run (a finding) when a failure says nothing: a code of
 * SRT_OK, an empty or unterminated message, a detail offset outside the
 * message. what names the call in the report. */
void fuzz_check_error(const struct srt_error *err, const char *what);

/* The folder of the small meshes a fuzzed scene may name (tests/fuzz/
 * meshes, or $SRT_FUZZ_MESH_DIR), as the loader's base_dir. */
const char *fuzz_mesh_dir(void);

/* Sets the scene harnesses' stand-in for mesh import (below) up:
 * real_meshes, the named mesh loads through the real import; else a unit
 * sphere stands for it (the loader's path through a mesh object that
 * loads, without the import's cost). Then makes sure the loader's mesh
 * objects reach the stand-in (the link's --wrap): aborts, saying so, when
 * they no longer do, so that a change of the loader cannot silently let
 * fuzzed paths open any file. */
void fuzz_mesh_stand_in_init(bool real_meshes);

/* The stand-in itself, linked with -Wl,--wrap=srt_scene_add_mesh_file
 * (fuzz_stand_in.c): a mesh object whose file's last component names one
 * of the meshes in fuzz_mesh_dir() loads that mesh (or its sphere); any
 * other name fails as a missing file would. Why: the scene harnesses fuzz
 * sewerrt's loader, commit and renderer, and must stay fast and
 * deterministic; a fuzzed path may name anything on the machine (a
 * device, a 30 MB scan, a file that crashes assimp), and the importer has
 * its own harness (fuzz_mesh.c). */
int __wrap_srt_scene_add_mesh_file(struct srt_scene *s, const char *path, int material,
				   const struct srt_pivot *pivot, struct srt_error *err);

/* The same for image textures (-Wl,--wrap=srt_scene_add_texture): an
 * image whose file's last component names an image file of
 * fuzz_mesh_dir() (at most 16 KB) is decoded for real, any other as a
 * missing file would be; patterns pass unchanged. fuzz_mesh_stand_in_init
 * checks that the loader's textures reach it. */
int __wrap_srt_scene_add_texture(struct srt_scene *s, const struct srt_texture *tex,
				 struct srt_error *err);

#endif
