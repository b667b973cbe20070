// The rig's traverse: a marker per stop at the rig's height, the path joining them in order,
// a tick per heading, and picking a stop by clicking it.
import * as THREE from 'three';

export class Stops {
  constructor(scene) {
    this.stops = scene.stops;
    this.group = new THREE.Group();
    this.markers = [];
    const markerMaterial = new THREE.MeshBasicMaterial({ color: 0xff40c0 });
    this.selectedMaterial = new THREE.MeshBasicMaterial({ color: 0xffff40 });
    this.markerMaterial = markerMaterial;
    const sphere = new THREE.SphereGeometry(0.06, 16, 12);
    const path = [];
    const ticks = [];
    for (const [index, stop] of this.stops.entries()) {
      const p = new THREE.Vector3(...stop.position);
      const marker = new THREE.Mesh(sphere, markerMaterial);
      marker.position.copy(p);
      marker.userData.stopIndex = index;
      this.markers.push(marker);
      this.group.add(marker);
      path.push(p);
      for (const v of stop.views) {
        ticks.push(p, p.clone().add(new THREE.Vector3(Math.cos(v.yaw_rad), Math.sin(v.yaw_rad), 0)
                                      .multiplyScalar(0.18)));
      }
    }
    if (path.length > 1)
      this.group.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(path),
                                    new THREE.LineBasicMaterial({ color: 0xff40c0 })));
    if (ticks.length)
      this.group.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(ticks),
                                            new THREE.LineBasicMaterial({ color: 0xffd0f0 })));
    this.raycaster = new THREE.Raycaster();
    this.selected = -1;
    this.meanZ = path.length ? path.reduce((sum, p) => sum + p.z, 0) / path.length : 0;
  }

  // Walking at the rig's height, markers there would stand in the way: they move down to the
  // floor (floorZ + 5 cm); with null they return to the rig's height.
  lowerTo(floorZ) {
    this.group.position.z = floorZ === null ? 0 : floorZ + 0.05 - this.meanZ;
    this.group.updateMatrixWorld(true);
  }

  // The stop under the pointer (normalised device coordinates), or -1.
  pick(ndc, camera) {
    camera.updateMatrixWorld();  // the pose may have moved since the last frame drawn
    this.raycaster.setFromCamera(ndc, camera);
    const hit = this.raycaster.intersectObjects(this.markers, false)[0];
    return hit ? hit.object.userData.stopIndex : -1;
  }

  select(index) {
    if (this.selected >= 0) this.markers[this.selected].material = this.markerMaterial;
    this.selected = index;
    if (index >= 0) this.markers[index].material = this.selectedMaterial;
  }
}
