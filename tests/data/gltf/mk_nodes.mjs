// Writes nodes.glb with glTF Transform (an independent glTF writer): a quad as a triangle strip,
// drawn by a plain node and by a child (scale 2, translation (0, 0, 1)) of a parent (translation
// (10, 0, 0), rotation +90 deg about y); and a triangle fan whose positions are a sparse accessor.
import { Document, NodeIO } from '@gltf-transform/core';
const doc = new Document();
const buf = doc.createBuffer();
const quad = doc.createAccessor().setType('VEC3').setBuffer(buf)
  .setArray(new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]));
const strip = doc.createMesh('quad').addPrimitive(doc.createPrimitive().setAttribute('POSITION', quad).setMode(5));
const fanPos = doc.createAccessor().setType('VEC3').setBuffer(buf).setSparse(true)
  .setArray(new Float32Array([0, 0, 0, 0, 0, 0, 3, 0, 0, 0, 0, -3, 0, 0, 0, 0, 0, 0]));
const fanIdx = doc.createAccessor().setType('SCALAR').setBuffer(buf).setArray(new Uint16Array([1, 2, 3]));
const fan = doc.createMesh('fan').addPrimitive(
  doc.createPrimitive().setAttribute('POSITION', fanPos).setIndices(fanIdx).setMode(6));
const child = doc.createNode('child').setMesh(strip).setScale([2, 2, 2]).setTranslation([0, 0, 1]);
const parent = doc.createNode('parent').setTranslation([10, 0, 0])
  .setRotation([0, Math.SQRT1_2, 0, Math.SQRT1_2]).addChild(child);
doc.createScene('main').addChild(parent).addChild(doc.createNode('plain').setMesh(strip))
  .addChild(doc.createNode('fan').setMesh(fan));
await new NodeIO().write(process.argv[2], doc);
