// The thesis's comparison scene (scenes/thesis.json, sewerrt's built-in
// default scene) for POV-Ray 3.7, for `make bench` (bench/run.sh).
//
// Coordinates: sewerrt is right-handed (x right, y up, the camera looks
// down -z); POV-Ray is left-handed. Every z below is sewerrt's z negated
// (the scene mirrored in the x-y plane), which maps one onto the other with
// the image's x and y unchanged.
//
// How each sewerrt setting is carried over (docs/benchmarks.md has more):
// - camera: sewerrt's pinhole sits d_s = (real_width/2) / tan(fov/2) in
//   front of the camera position P_k, along the view direction; rays start
//   there. POV's perspective camera is put at that pinhole, with the same
//   48 degree horizontal angle and square pixels.
// - lights: sewerrt's inverse_square light is colour * intensity / r^2.
//   POV's fade_power 2 gives colour * 2 / (1 + (r / fade_distance)^2); with
//   fade_distance D small against every distance in the scene (r >= 5 here)
//   and the colour scaled by 1 / (2 D^2), that is the same to a relative
//   (D / r)^2 (at most 4e-6 for D = 0.01).
// - finish: ambient = r_a, diffuse = r_d, phong = r_z, phong_size = h,
//   reflection = k_r. POV's phong highlight is light colour * phong *
//   (v.r)^phong_size like sewerrt's eq. 20.
// - glass: sewerrt weights the refracted ray by k_t at each surface and
//   filters it by the colour once (on the way in), k_t^2 * C through a
//   sphere. POV filters at each surface by (filter * C + transmit); half
//   filter, half transmit gives ((1 + C) / 2)^2 k_t^2, equal to k_t^2 C to
//   first order in (1 - C) (0.9506 against 0.95 in red). POV scales the
//   surface's own ambient and diffuse by its opacity 1 - (filter + transmit)
//   = 0.15, so the glass's diffuse is 0.05 / 0.15 here.
// - depth: POV counts the primary ray as trace level 1, so sewerrt's depth 5
//   (the primary ray and 5 more levels) is max_trace_level 6.
// - sewerrt's min_weight 1/512 is adc_bailout 1/512.
// Render: povray +W1920 +H1080 -A +WT1 File_Gamma=sRGB +FN bench/thesis.pov

#version 3.7;

global_settings {
	assumed_gamma 1.0
	ambient_light rgb <1, 1, 1>
	max_trace_level 6
	adc_bailout 1 / 512
}

background { rgb <0.08, 0.08, 0.12> }

// sewerrt: position (0, 7, 16), look_at (0, 0, 1), fov 48, real_width 2.
#declare P_k = <0, 7, -16>;
#declare Look = <0, 0, -1>;
#declare Half_fov = radians(48 / 2);
#declare D_s = 1 / tan(Half_fov);
#declare Pinhole = P_k + D_s * vnormalize(Look - P_k);

#ifndef (Orbit_frames)
camera {
	perspective
	location Pinhole
	up y
	right x * image_width / image_height
	angle 48
	look_at Look
}
#else
// The dataset row of make bench (bench/dataset.sh): frame clock of an
// orbit of Orbit_frames poses, radius 15 about (0, 7, 1) in sewerrt's
// coordinates, each looking at (0, 0, 1): the poses of the TUM file the
// script writes for sewerrt (z negated here, as everywhere in this file).
#declare Orbit_angle = 2 * pi * clock / Orbit_frames;
camera {
	perspective
	location <15 * sin(Orbit_angle), 7, -(1 + 15 * cos(Orbit_angle))>
	up y
	right x * image_width / image_height
	angle 48
	look_at <0, 0, -1>
}
#end

// sewerrt: intensity 35, falloff inverse_square.
#declare Fade_d = 0.01;
#declare Light_scale = 35 / (2 * Fade_d * Fade_d);
#macro Thesis_light(Pos, Col)
	light_source {
		Pos
		rgb Col * Light_scale
		fade_distance Fade_d
		fade_power 2
	}
#end
Thesis_light(<-4, 7, 4>, <1, 0, 0>)
Thesis_light(<4, 7, 4>, <0, 1, 0>)
Thesis_light(<-4, 7, -4>, <0, 0, 1>)
Thesis_light(<4, 7, -4>, <1, 1, 1>)

#macro Thesis_texture(Col, Amb, Dif, Spec, Shin, Refl)
	texture {
		pigment { rgb Col }
		finish {
			ambient Amb
			diffuse Dif
			phong Spec
			phong_size Shin
			reflection { Refl }
		}
	}
#end

// The board: 12 x 12, in the plane y = 0, a sheet with no inside.
mesh {
	triangle { <-6, 0, -6>, <6, 0, -6>, <6, 0, 6> }
	triangle { <-6, 0, -6>, <6, 0, 6>, <-6, 0, 6> }
	Thesis_texture(<0.85, 0.85, 0.8>, 0.1, 0.9, 0.1, 8, 0)
}

sphere { <-3, 1, 3>, 1 Thesis_texture(<0.9, 0.2, 0.2>, 0.1, 0.9, 0.0, 1, 0) }     // red
sphere { <0, 1, 3>, 1 Thesis_texture(<0.2, 0.9, 0.2>, 0.1, 0.8, 0.5, 40, 0) }     // green
sphere { <3, 1, 3>, 1 Thesis_texture(<0.2, 0.3, 0.9>, 0.1, 0.7, 0.8, 120, 0.2) } // blue
sphere { <-3, 1, 0>, 1 Thesis_texture(<0.9, 0.8, 0.2>, 0.1, 0.9, 0.2, 10, 0) }    // yellow
sphere { <0, 1, 0>, 1 Thesis_texture(<0.95, 0.95, 0.95>, 0.0, 0.05, 0.9, 200, 0.9) } // mirror
sphere { <-3, 1, -3>, 1 Thesis_texture(<0.9, 0.9, 0.9>, 0.1, 0.8, 0.6, 60, 0) }   // white
sphere { <0, 1, -3>, 1 Thesis_texture(<0.8, 0.2, 0.8>, 0.1, 0.8, 0.6, 80, 0.1) }  // magenta
sphere { <3, 1, -3>, 1 Thesis_texture(<0.2, 0.8, 0.8>, 0.1, 0.6, 0.8, 150, 0.4) } // cyan

// glass: colour (0.95, 0.97, 1), diffuse 0.05, specular 0.9, shininess 200,
// reflection 0.1, transparency 0.85, ior 1.5.
sphere {
	<3, 1, 0>, 1
	texture {
		pigment { rgbft <0.95, 0.97, 1.0, 0.425, 0.425> }
		finish {
			ambient 0
			diffuse 0.05 / 0.15
			phong 0.9
			phong_size 200
			reflection { 0.1 }
		}
	}
	interior { ior 1.5 }
}
