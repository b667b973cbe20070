// Two ways to move: orbit around the map (three.js OrbitControls, z up) and walk through it at
// the rig's camera height (drag to look, W A S D or the arrow keys to move, shift to hurry).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export class Navigation {
  constructor(camera, element, onChange) {
    this.camera = camera;
    this.element = element;
    this.onChange = onChange;
    this.orbit = new OrbitControls(camera, element);
    this.orbit.addEventListener('change', onChange);
    this.mode = 'orbit';
    this.keys = new Set();
    this.yaw = 0;
    this.pitch = 0;
    this.eyeZ = 1.5;
    this.speed = 1.2;  // [m/s]
    this.dragging = null;
    element.addEventListener('pointerdown', (e) => {
      if (this.mode === 'walk') this.dragging = { x: e.clientX, y: e.clientY };
    });
    window.addEventListener('pointerup', () => { this.dragging = null; });
    window.addEventListener('pointermove', (e) => {
      if (this.mode !== 'walk' || !this.dragging) return;
      this.yaw -= (e.clientX - this.dragging.x) * 0.004;
      this.pitch = THREE.MathUtils.clamp(this.pitch - (e.clientY - this.dragging.y) * 0.004,
                                         -1.4, 1.4);
      this.dragging = { x: e.clientX, y: e.clientY };
      this.applyWalkView();
    });
    window.addEventListener('keydown', (e) => {
      if (this.mode === 'walk') { this.keys.add(e.code); this.onChange(); }
    });
    window.addEventListener('keyup', (e) => this.keys.delete(e.code));
  }

  // Orbit around `target` from `from` (both THREE.Vector3).
  setOrbit(target, from) {
    this.mode = 'orbit';
    this.orbit.enabled = true;
    this.camera.position.copy(from);
    this.orbit.target.copy(target);
    this.orbit.update();
    this.onChange();
  }

  // Stand at (x, y) with the eye at eyeZ, looking along yaw [rad] (counter-clockwise from +x).
  setWalk(x, y, eyeZ, yaw) {
    this.mode = 'walk';
    this.orbit.enabled = false;
    this.eyeZ = eyeZ;
    this.yaw = yaw;
    this.pitch = 0;
    this.camera.position.set(x, y, eyeZ);
    this.applyWalkView();
  }

  applyWalkView() {
    const d = new THREE.Vector3(Math.cos(this.yaw) * Math.cos(this.pitch),
                                Math.sin(this.yaw) * Math.cos(this.pitch), Math.sin(this.pitch));
    this.camera.lookAt(this.camera.position.clone().add(d));
    this.onChange();
  }

  // Moves the walker by the keys held; returns whether it moved (the frame needs drawing).
  update(dt) {
    if (this.mode !== 'walk' || this.keys.size === 0) return false;
    const forward = new THREE.Vector3(Math.cos(this.yaw), Math.sin(this.yaw), 0);
    const left = new THREE.Vector3(-forward.y, forward.x, 0);
    const step = new THREE.Vector3();
    const k = this.keys;
    if (k.has('KeyW') || k.has('ArrowUp')) step.add(forward);
    if (k.has('KeyS') || k.has('ArrowDown')) step.sub(forward);
    if (k.has('KeyA')) step.add(left);
    if (k.has('KeyD')) step.sub(left);
    if (k.has('ArrowLeft')) this.yaw += 1.5 * dt;
    if (k.has('ArrowRight')) this.yaw -= 1.5 * dt;
    const fast = k.has('ShiftLeft') || k.has('ShiftRight') ? 3 : 1;
    if (step.lengthSq() > 0) this.camera.position.addScaledVector(step.normalize(),
                                                                  this.speed * fast * dt);
    this.camera.position.z = this.eyeZ;
    this.applyWalkView();
    return true;
  }
}
