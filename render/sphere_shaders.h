// GLSL 3.30 core sources of the impostor shaders. Variants are selected by #defines prepended
// at compile time (PERSPECTIVE, ID_PASS) so no uniform branch runs per fragment.
#pragma once

namespace perigran::render::shaders {

inline constexpr const char* kSphereVertex = R"GLSL(
layout(location = 0) in vec4 a_centre_radius;
layout(location = 1) in vec4 a_colour;
layout(location = 2) in vec3 a_occlusion;
layout(location = 3) in uint a_code;

uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_position;          // view-space point on the quad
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
  float half_size = radius * distance / sqrt(max(distance * distance - radius * radius, 1e-6));
  vec3 position = centre + (corner.x * side + corner.y * lift) * half_size;
#else
  // The quad sits at the sphere's front so its own depth bounds the surface's from the front.
  vec3 position = centre + vec3(corner * radius, radius);
#endif
  v_position = position;
  v_centre = centre;
  v_radius = radius;
  v_colour = a_colour.rgb;
  v_occlusion = mat3(u_view) * a_occlusion;
  v_code = a_code;
  gl_Position = u_projection * vec4(position, 1.0);
}
)GLSL";

inline constexpr const char* kSphereFragment = R"GLSL(
#ifdef CONSERVATIVE_DEPTH
#extension GL_ARB_conservative_depth : enable
layout(depth_greater) out float gl_FragDepth;
#endif
uniform mat4 u_projection;
uniform float u_occlusion_strength;

in vec3 v_position;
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
#ifdef PERSPECTIVE
  vec3 direction = normalize(v_position);
  float b = dot(direction, v_centre);
  float h = b * b - dot(v_centre, v_centre) + v_radius * v_radius;
  if (h < 0.0) discard;
  vec3 hit = direction * (b - sqrt(h));
  vec3 to_eye = -direction;
#else
  vec2 offset = v_position.xy - v_centre.xy;
  float h = v_radius * v_radius - dot(offset, offset);
  if (h < 0.0) discard;
  vec3 hit = vec3(v_position.xy, v_centre.z + sqrt(h));
  vec3 to_eye = vec3(0.0, 0.0, 1.0);
#endif
  vec4 clip = u_projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * (clip.z / clip.w) + 0.5;
#ifdef ID_PASS
  out_code = v_code;
#else
  vec3 normal = (hit - v_centre) / v_radius;
  // Key light from the upper left, in front of the viewer.
  const vec3 light = vec3(-0.408, 0.408, 0.816);
  float diffuse = max(dot(normal, light), 0.0);
  vec3 reflected = reflect(-light, normal);
  float specular = pow(max(dot(reflected, to_eye), 0.0), 32.0);
  float occlusion = clamp(dot(normal, v_occlusion) * u_occlusion_strength, 0.0, 0.6);
  float ambient = 0.38 * (1.0 - occlusion);
  float lit = ambient + 0.62 * diffuse * (1.0 - 0.5 * occlusion);
  out_colour = vec4(v_colour * lit + vec3(0.22 * specular * (1.0 - occlusion)), 1.0);
#endif
}
)GLSL";

} // namespace perigran::render::shaders
