// GLSL 3.30 core sources of the impostor shaders. Variants are selected by #defines prepended
// at compile time (PERSPECTIVE, ID_PASS) so no uniform branch runs per fragment.
#pragma once

namespace perigran::render::shaders {

inline constexpr const char* kSphereVertex = R"GLSL(
layout(location = 0) in vec4 a_centre_radius;
layout(location = 1) in vec4 a_colour;
layout(location = 2) in vec3 a_occlusion;
layout(location = 3) in uint a_code;
layout(location = 4) in vec4 a_rect; // x0, y0, x1, y1 in NDC; x0 > x1: the whole quad

uniform mat4 u_view;
uniform mat4 u_projection;

flat out vec3 v_centre;       // view-space sphere centre
flat out float v_radius;
flat out vec3 v_colour;
flat out vec3 v_occlusion;    // view-space occlusion vector
flat out uint v_code;

void main() {
  // The four corners of a triangle strip, from the vertex index alone (no vertex buffer).
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
  vec3 centre = (u_view * vec4(a_centre_radius.xyz, 1.0)).xyz;
  float radius = a_centre_radius.w;
#ifdef PERSPECTIVE
  // A quad facing the eye, through the centre, just covering the silhouette cone.
  float distance = length(centre);
  vec3 toward = centre / distance;
  vec3 side = normalize(cross(toward, abs(toward.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
  vec3 lift = cross(side, toward);
  // 0.1 % wider than the silhouette (here and below), so that every pixel the sphere covers
  // (h ≥ 0 below, in single precision) is inside the quad, as it is inside a piece's rectangle:
  // what a sphere covers does not depend on how it is drawn.
  float half_size = 1.001 * radius * distance / sqrt(max(distance * distance - radius * radius, 1e-6));
  vec3 position = centre + (corner.x * side + corner.y * lift) * half_size;
#else
  // The quad sits at the sphere's front so its own depth bounds the surface's from the front.
  vec3 position = centre + vec3(corner * (1.001 * radius), radius);
#endif
  v_centre = centre;
  v_radius = radius;
  v_colour = a_colour.rgb;
  v_occlusion = mat3(u_view) * a_occlusion;
  v_code = a_code;
  gl_Position = u_projection * vec4(position, 1.0);
  if (a_rect.x <= a_rect.z) {
    // A piece (occlusion_cull.h): the rectangle itself, in NDC, at the depth of the quad's
    // centre. Nothing is clipped, so no output is interpolated: the flat values reach every
    // pixel exactly as for the whole quad, and the fragment shader needs nothing else.
#ifdef PERSPECTIVE
    vec4 at = u_projection * vec4(centre, 1.0);
#else
    vec4 at = u_projection * vec4(centre + vec3(0.0, 0.0, radius), 1.0);
#endif
    vec2 ndc = mix(a_rect.xy, a_rect.zw, 0.5 * (corner + 1.0));
    gl_Position = vec4(ndc * at.w, at.z, at.w);
  }
}
)GLSL";

inline constexpr const char* kSphereFragment = R"GLSL(
#ifdef CONSERVATIVE_DEPTH
#extension GL_ARB_conservative_depth : enable
layout(depth_greater) out float gl_FragDepth;
#endif
uniform mat4 u_projection;
uniform float u_occlusion_strength;
uniform vec2 u_viewport;          // width, height in pixels
uniform vec2 u_inverse_scale;     // 1 / P[0][0], 1 / P[1][1]
flat in vec3 v_centre;
flat in float v_radius;
flat in vec3 v_colour;
flat in vec3 v_occlusion;
flat in uint v_code;

#ifdef ID_PASS
out uint out_code;
#else
out vec4 out_colour;
#endif

void main() {
  // The pixel's point (orthographic) or ray (perspective) in view space, from the pixel alone:
  // not interpolated over the quad, so a sphere drawn in pieces shades every pixel exactly as
  // drawn whole, and the same depth breaks the same ties.
  vec2 view_xy = (2.0 * gl_FragCoord.xy / u_viewport - 1.0) * u_inverse_scale;
#ifdef PERSPECTIVE
  vec3 direction = normalize(vec3(view_xy, -1.0));
  float b = dot(direction, v_centre);
  // r² − ℓ², ℓ the ray's distance from the centre, from the perpendicular itself: b² − |c|²
  // would cancel away ~1e-3 of a unit at a hundred units from the eye, and the silhouette's
  // pixels would then depend on rounding.
  vec3 perpendicular = v_centre - b * direction;
  float h = v_radius * v_radius - dot(perpendicular, perpendicular);
  if (h < 0.0) discard;
  vec3 hit = direction * (b - sqrt(h));
  vec3 to_eye = -direction;
#else
  vec2 offset = view_xy - v_centre.xy;
  float h = v_radius * v_radius - dot(offset, offset);
  if (h < 0.0) discard;
  vec3 hit = vec3(view_xy, v_centre.z + sqrt(h));
  vec3 to_eye = vec3(0.0, 0.0, 1.0);
#endif
  // Only the depth row of the projection matters: z_clip = P[2][2] z + P[3][2], w_clip = −z
  // (perspective) or 1 (orthographic).
  float z_clip = u_projection[2][2] * hit.z + u_projection[3][2];
#ifdef PERSPECTIVE
  gl_FragDepth = 0.5 * (z_clip / -hit.z) + 0.5;
#else
  gl_FragDepth = 0.5 * z_clip + 0.5;
#endif
#ifdef ID_PASS
  out_code = v_code;
#else
  vec3 normal = (hit - v_centre) / v_radius;
  // Key light from the upper left, in front of the viewer.
  const vec3 light = vec3(-0.408, 0.408, 0.816);
  float diffuse = max(dot(normal, light), 0.0);
  vec3 reflected = reflect(-light, normal);
  float specular = max(dot(reflected, to_eye), 0.0); // raised to the 32nd power by squaring
  specular *= specular;
  specular *= specular;
  specular *= specular;
  specular *= specular;
  specular *= specular;
  float occlusion = clamp(dot(normal, v_occlusion) * u_occlusion_strength, 0.0, 0.6);
  float ambient = 0.38 * (1.0 - occlusion);
  float lit = ambient + 0.62 * diffuse * (1.0 - 0.5 * occlusion);
  out_colour = vec4(v_colour * lit + vec3(0.22 * specular * (1.0 - occlusion)), 1.0);
#endif
}
)GLSL";

} // namespace perigran::render::shaders
