// Writes a glb in which one triangle mesh is drawn by three nodes with different translations,
// rotations and scales (glTF Transform); `gltf-transform instance` turns it into one node with
// EXT_mesh_gpu_instancing (instances.glb). Both must read as the same triangles.
import { Document, NodeIO } from '@gltf-transform/core';
const doc = new Document();
const buf = doc.createBuffer();
const pos = doc.createAccessor().setType('VEC3').setBuffer(buf)
  .setArray(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]));
const mesh = doc.createMesh('tri').addPrimitive(doc.createPrimitive().setAttribute('POSITION', pos));
const s = Math.SQRT1_2;
const scene = doc.createScene();
scene.addChild(doc.createNode('a').setMesh(mesh).setTranslation([0, 0, 0]));
scene.addChild(doc.createNode('b').setMesh(mesh).setTranslation([5, 0, 0]).setRotation([0, s, 0, s]));
scene.addChild(doc.createNode('c').setMesh(mesh).setTranslation([0, 2, 5]).setScale([2, 3, 1]));
await new NodeIO().write(process.argv[2], doc);
