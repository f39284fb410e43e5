// make bench's textured scene (bench/textured.json) for POV-Ray 3.7
// (bench/run.sh). The carrying over of camera, point lights and finishes is
// bench/thesis.pov's: every z is sewerrt's negated, and an inverse_square
// light is colour * I / (2 f^2) with fade_distance f, fade_power 2.
//
// - The board's image: sewerrt maps the board's uv as u = 0.5 + x / W,
//   v = 0.5 - z / D (docs/scene-format.md), uv (0, 0) the image's
//   bottom-left; POV-Ray's image_map puts the image on its x-y unit square,
//   bottom-left at the origin. Centred, turned onto the ground (POV's
//   rotate x * 90 takes +y to +z, which is sewerrt's -z) and scaled to the
//   board, the two agree. interpolate 2 is bilinear between texel centres,
//   sewerrt's "filter": "bilinear".
// - The area light (tests/test_povray.c says why each part): POV-Ray's
//   grid of n x n lights spans its axes edge to edge, so sewerrt's edges
//   are POV's times n / (n - 1), which puts POV's grid on the centres of
//   sewerrt's strata; spotlight radius -90 falloff 90 tightness 1 gives each
//   grid light the cosine of a one-sided emitter, and area_illumination on
//   shades each from its own direction. POV-Ray then scales the unoccluded
//   sum by the share of unblocked grid lights where sewerrt weighs each:
//   the two differ in penumbrae only.
// Render: povray +W800 +H600 -A File_Gamma=sRGB +FN bench/textured.pov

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
#declare D_s = 1 / tan(radians(48 / 2));
camera {
	perspective
	location P_k + D_s * vnormalize(Look - P_k)
	up y
	right x * image_width / image_height
	angle 48
	look_at Look
}

#declare Fade_d = 0.001;
#macro Fade_scale(I) I / (2 * Fade_d * Fade_d) #end

// sewerrt: rect light at (-2, 8, 2), edges 8/3 along x and z, 16 samples,
// intensity 90, white, emitting down.
light_source {
	<-2, 8, -2>
	rgb Fade_scale(90)
	spotlight
	point_at <-2, -1, -2>
	radius -90
	falloff 90
	tightness 1
	area_light <2, 0, 0>, <0, 0, 2>, 4, 4
	area_illumination on
	fade_distance Fade_d
	fade_power 2
}

// sewerrt: point light at (5, 6, -3), colour (0.6, 0.7, 1), intensity 30.
light_source {
	<5, 6, 3>
	rgb <0.6, 0.7, 1.0> * Fade_scale(30)
	fade_distance Fade_d
	fade_power 2
}

#macro Plain_texture(Col, Amb, Dif, Spec, Shin, Refl)
	texture {
		pigment { rgb Col }
		finish { ambient Amb diffuse Dif phong Spec phong_size Shin reflection { Refl } }
	}
#end

// The board: 12 x 12 in the plane y = 0, the test grid on it.
mesh {
	triangle { <-6, 0, -6>, <6, 0, -6>, <6, 0, 6> }
	triangle { <-6, 0, -6>, <6, 0, 6>, <-6, 0, 6> }
	texture {
		pigment {
			image_map { png "../scenes/textures/grid.png" interpolate 2 }
			translate <-0.5, -0.5, 0>
			rotate x * 90
			scale <12, 1, 12>
		}
		finish { ambient 0.1 diffuse 0.9 phong 0.1 phong_size 8 }
	}
}

sphere { <-3, 1, 2>, 1 Plain_texture(<0.9, 0.2, 0.2>, 0.1, 0.9, 0.0, 1, 0) }    // red
sphere { <0, 1, 3>, 1 Plain_texture(<0.2, 0.9, 0.2>, 0.1, 0.8, 0.5, 40, 0) }    // green
sphere { <3, 1, 2>, 1 Plain_texture(<0.2, 0.3, 0.9>, 0.1, 0.7, 0.8, 120, 0) }   // blue
sphere { <0, 1.2, -1.5>, 1.2 Plain_texture(<0.95, 0.95, 0.95>, 0.0, 0.05, 0.9, 200, 0.9) } // mirror
