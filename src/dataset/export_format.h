/* The calibration and pose exports (srt_export_*, sewerrt.h): what the
 * formats share — the rig resolved into each camera's calibration
 * (camera/calibration.h), the conversions between families, numbers
 * written so that they read back exactly, the files' places under the
 * dataset's folder (export_format.c) — and each format's two calls, one
 * file a format: opencv.c, kalibr.c, basalt.c, colmap.c, nerfstudio.c,
 * tum.c. export.c resolves the rig and dispatches over them.
 * docs/exports.md states every file. */
#ifndef SRT_DATASET_EXPORT_FORMAT_H
#define SRT_DATASET_EXPORT_FORMAT_H

#include <stdio.h>

#include "camera/calibration.h"
#include "camera/state.h"
#include "sewerrt/sewerrt.h"

/* One camera of the rig as the formats see it. */
struct export_cam {
	const char *name;
	const struct camera *cam;
	const char *model; /* the model's canonical name, for messages */
	/* The camera in vision terms, in the family the format writes (a
	 * format's accept call may convert it); has_form false: the model
	 * has none, why_not says why. */
	bool has_form;
	const char *why_not;
	struct camera_calibration calib;
	/* The largest angle from the view axis of a ray the image holds
	 * (radians): theta_max, or less where the image's corners lie
	 * inside the image circle. */
	double theta_image;
	struct srt_pose body_from_camera;
};

/* What a format's write call writes. */
struct export_job {
	const char *dir; /* the dataset's folder */
	const struct export_cam *cams;
	size_t ncams;
	const struct srt_export_frame *frames;
	size_t nframes;
};

/* Each format: accept says whether it states the camera exactly (it may
 * convert c->calib into the family it writes), else false with *why, a
 * phrase following "camera NAME (MODEL model)"; write writes its files
 * under job->dir, all or nothing (core/temp_file.h), with err naming the
 * file. Only called for cameras that have a vision form, except TUM's. */
bool export_opencv_accept(struct export_cam *c, const char **why);
bool export_opencv_write(const struct export_job *job, struct srt_error *err);
bool export_kalibr_accept(struct export_cam *c, const char **why);
bool export_kalibr_write(const struct export_job *job, struct srt_error *err);
bool export_basalt_accept(struct export_cam *c, const char **why);
bool export_basalt_write(const struct export_job *job, struct srt_error *err);
bool export_colmap_accept(struct export_cam *c, const char **why);
bool export_colmap_write(const struct export_job *job, struct srt_error *err);
bool export_nerfstudio_accept(struct export_cam *c, const char **why);
/* nerfstudio's camera_model is one for the whole file: every camera's
 * family must be the same. false with *why (a sentence) and *culprit the
 * first camera that differs. */
bool export_nerfstudio_rig(const struct export_cam *cams, size_t n, size_t *culprit,
			   const char **why);
bool export_nerfstudio_write(const struct export_job *job, struct srt_error *err);
bool export_tum_write(const struct export_job *job, struct srt_error *err);

/* The conversions between families, exact up to rounding; each false
 * (with *why) where the family cannot be converted, c unchanged.
 * UCM -> OMNI_RADTAN (Mei's form, no distortion): dividing the UCM's
 * denominator alpha |d| + (1 - alpha) Z by 1 - alpha gives Mei's
 * Z + xi |d| with xi = alpha / (1 - alpha) and gamma = f / (1 - alpha),
 * for alpha < 1. An EUCM with beta = 1 is a UCM and converts too. */
bool export_ucm_as_omni(struct camera_calibration *c, const char **why);
/* OMNI_RADTAN without distortion -> UCM: the inverse, alpha = xi / (1 +
 * xi), f = gamma / (1 + xi). */
bool export_omni_as_ucm(struct camera_calibration *c, const char **why);
/* UCM -> EUCM with beta = 1 (the same formula). */
bool export_ucm_as_eucm(struct camera_calibration *c);

/* export_cam.theta_image of a camera: the largest angle from the view
 * axis of a ray its image holds. */
double export_image_theta(const struct camera *cam);

/* world_from_camera of camera c at frame f. */
struct srt_pose export_world_from_camera(const struct export_job *job, size_t f, size_t c);
/* camera_from_body's rotation (row-major) and translation. */
void export_camera_from_body(const struct export_cam *c, double r[3][3], double t[3]);

/* Numbers as text that reads back as the same double: the shortest of
 * %.15g, %.16g, %.17g that does (-0 written as 0). The YAML form adds ".0" where the text
 * has no '.', so that YAML 1.1 readers (PyYAML, Kalibr's) read a float
 * and not an integer or, for "1e-05", a string. */
#define EXPORT_NUM 40
const char *export_num(char buf[EXPORT_NUM], double v);
const char *export_yaml_num(char buf[EXPORT_NUM], double v);

/* dir/rel, malloc'd; NULL (with err) when out of memory. */
char *export_path(const char *dir, const char *rel, struct srt_error *err);
/* Creates the folders of rel (a relative path of folders, "a/b/c") under
 * dir, which must exist; those that exist stay. */
bool export_make_folders(const char *dir, const char *rel, struct srt_error *err);

/* One path a camera, prefix NAME suffix ("poses/" "cam0" ".txt"),
 * malloc'd; NULL (with err) when out of memory. export_free_paths frees
 * them. */
char **export_camera_paths(const struct export_job *job, const char *prefix,
			   const char *suffix, struct srt_error *err);
void export_free_paths(char **paths, size_t n);

/* Writes fn's content into each of n files, all or nothing
 * (temp_write_all): paths[k] relative to job->dir, ctx[k] passed to fn. */
typedef bool (*export_write_fn)(FILE *f, const char *path, const struct export_job *job,
				size_t index, struct srt_error *err);
bool export_write_files(const struct export_job *job, const char *const *paths, size_t n,
			export_write_fn fn, struct srt_error *err);

#endif
