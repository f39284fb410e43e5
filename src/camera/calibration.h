/* What a camera model is in vision terms: the family of calibration model
 * that states it exactly, and its values. Each model's file fills a
 * struct camera_calibration from its derived state (struct camera after
 * set-up) through its descriptor's hook (camera/model.h), or says why no
 * family states it; the calibration exports (src/dataset/) write these
 * families in each format's own words and conventions.
 *
 * The values are sewerrt's: fx, fy in pixels, (cx, cy) in continuous
 * image coordinates ((0, 0) the top-left corner of the image; OpenCV,
 * Kalibr and basalt put the centre of the top-left pixel there, so their
 * cx is this cx - 1/2), the camera frame OpenCV's (x right, y down, z
 * forward). A direction (X, Y, Z) of that frame lands on (px, py) by the
 * family's formula:
 *
 *   PINHOLE_RADTAN   x = X/Z, y = Y/Z, r^2 = x^2 + y^2 (Z > 0),
 *                    x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2),
 *                    y' = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y,
 *                    px = fx x' + cx, py = fy y' + cy (OpenCV's projectPoints with
 *                    five coefficients).
 *   KB4              theta = atan2(|(X, Y)|, Z), theta_d = theta (1 + k1 theta^2 +
 *                    k2 theta^4 + k3 theta^6 + k4 theta^8), (px, py) = (cx, cy) +
 *                    (fx, fy) theta_d (X, Y) / |(X, Y)| (Kannala and Brandt 2006).
 *   DOUBLE_SPHERE    d1 = |(X, Y, Z)|, d2 = |(X, Y, xi d1 + Z)|, px = fx X / (alpha d2 +
 *                    (1 - alpha)(xi d1 + Z)) + cx, py alike (Usenko et al. 2018).
 *   UCM              d = |(X, Y, Z)|, px = fx X / (alpha d + (1 - alpha) Z) + cx, py
 *                    alike (the unified model in Usenko et al.'s alpha form).
 *   EUCM             d = sqrt(beta (X^2 + Y^2) + Z^2), then as the UCM (Khomutenko et
 *                    al. 2016; beta = 1 is the UCM).
 *   FOV              r_d = atan2(2 tan(w/2) |(X, Y)|, Z) / w, (px, py) = (cx, cy) +
 *                    (fx, fy) r_d (X, Y) / |(X, Y)| (Devernay and Faugeras 2001;
 *                    for Z > 0 it is their r_d = atan(2 r_u tan(w/2)) / w).
 *   OMNI_RADTAN      Xs = (X, Y, Z) / |(X, Y, Z)|, m = (Xs.x, Xs.y) / (Xs.z + xi), then
 *                    the radial-tangential distortion with k1, k2, p1, p2 (k3 = 0)
 *                    and px = fx m'x + cx, py alike (Mei and Rives 2007, OpenCV's
 *                    omnidir, Kalibr's omni-radtan; fx, fy are Mei's gamma1, gamma2).
 *   EQUIRECTANGULAR  the whole sphere on W x H: longitude atan2(X, Z) and latitude
 *                    atan2(-Y, |(X, Z)|) with px = W/2 + lon W / (2 pi),
 *                    py = H/2 - lat H / pi (fx = W / (2 pi), fy = H / pi).
 *
 * What the family cannot state is the camera's valid field: the directions
 * at most theta_max from the axis (the image circle of a fisheye, the
 * monotone part of a distortion), a mask over the image that a
 * calibration file has no field for (docs/exports.md). */
#ifndef SRT_CAMERA_CALIBRATION_H
#define SRT_CAMERA_CALIBRATION_H

enum calibration_family {
	CALIB_PINHOLE_RADTAN = 0, /* k1 k2 p1 p2 k3 */
	CALIB_KB4,                /* k1 k2 k3 k4 */
	CALIB_DOUBLE_SPHERE,      /* xi alpha */
	CALIB_UCM,                /* alpha */
	CALIB_EUCM,               /* alpha beta */
	CALIB_FOV,                /* w */
	CALIB_OMNI_RADTAN,        /* xi, k1 k2 p1 p2 */
	CALIB_EQUIRECTANGULAR     /* the whole sphere */
};
#define CALIB_FAMILY_COUNT 8

struct camera_calibration {
	enum calibration_family family;
	int width, height;
	double fx, fy, cx, cy; /* pixels; (cx, cy) continuous, as sewerrt's */
	/* The family's coefficients; the others are 0. */
	double k1, k2, k3, k4; /* PINHOLE_RADTAN: k1 k2 k3; KB4: k1..k4; OMNI_RADTAN: k1 k2 */
	double p1, p2;         /* PINHOLE_RADTAN, OMNI_RADTAN */
	double xi;             /* DOUBLE_SPHERE, OMNI_RADTAN */
	double alpha, beta;    /* DOUBLE_SPHERE (alpha), UCM (alpha), EUCM */
	double w;              /* FOV, radians */
	/* The valid field: directions at most theta_max from the view axis
	 * (radians); radius_max: the largest undistorted radius |(x, y)| the
	 * radial-tangential families take (INFINITY: unbounded). */
	double theta_max, radius_max;
};

struct camera;

/* "pinhole-radtan", "kb4", ... for messages; NULL out of range. */
const char *calibration_family_name(enum calibration_family family);
/* A calibration of family with cam's size, intrinsics and theta_max, the
 * coefficients 0 and radius_max unbounded: what each model's hook starts
 * from. */
struct camera_calibration calibration_of(const struct camera *cam,
					 enum calibration_family family);

#endif
