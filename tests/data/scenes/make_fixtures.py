#!/usr/bin/env python3
"""Writes the small scene fixtures of tests/engine (run from this folder; standard library only).

hierarchy.gltf   a wrapper node over two objects, TRS and matrix transforms, two meshes,
                 one of them with two primitives and two materials (y up, like every glTF)
bad_index.gltf   an index past the end of its vertices
empty_mesh.gltf  a mesh whose only primitive is points (no triangles)
bad_json.gltf    not JSON
truncated.glb    a GLB header that promises more bytes than the file has
two_groups.obj   two OBJ groups; huge.obj, degenerate.obj, nan_vertex.gltf/.ply: bad geometry
tri_ascii.ply, quad_binary.ply, bad_number.ply, bad_index.ply
"""
import base64, json, struct

def cube(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [(x0,y0,z0),(x1,y0,z0),(x1,y1,z0),(x0,y1,z0),(x0,y0,z1),(x1,y0,z1),(x1,y1,z1),(x0,y1,z1)]
    # counter-clockwise seen from outside
    t = [(0,2,1),(0,3,2),(4,5,6),(4,6,7),(0,1,5),(0,5,4),(1,2,6),(1,6,5),(2,3,7),(2,7,6),(3,0,4),(3,4,7)]
    return v, t

def gltf(meshes, nodes, scenes, materials, path):
    buf = b''; views = []; accs = []; gmeshes = []
    for prims in meshes:
        gp = []
        for verts, tris, mat in prims:
            pos = b''.join(struct.pack('<3f', *p) for p in verts)
            idx = b''.join(struct.pack('<3I', *t) for t in tris)
            parts = ((pos, 34962), (idx, 34963)) if tris else ((pos, 34962),)
            for data, target in parts:
                while len(buf) % 4: buf += b'\0'
                views.append({'buffer': 0, 'byteOffset': len(buf), 'byteLength': len(data), 'target': target})
                buf += data
            lo = [min(p[k] for p in verts) for k in range(3)]; hi = [max(p[k] for p in verts) for k in range(3)]
            accs.append({'bufferView': len(views)-(2 if tris else 1), 'componentType': 5126, 'count': len(verts), 'type': 'VEC3', 'min': lo, 'max': hi})
            if not tris:  # points only: a mesh without a surface
                accs[-1]['bufferView'] = len(views)-1
                gp.append({'attributes': {'POSITION': len(accs)-1}, 'mode': 0})
                continue
            accs.append({'bufferView': len(views)-1, 'componentType': 5125, 'count': 3*len(tris), 'type': 'SCALAR'})
            prim = {'attributes': {'POSITION': len(accs)-2}, 'indices': len(accs)-1}
            if mat is not None: prim['material'] = mat
            gp.append(prim)
        gmeshes.append({'primitives': gp})
    doc = {'asset': {'version': '2.0'}, 'scene': 0, 'scenes': scenes, 'nodes': nodes, 'meshes': gmeshes,
           'materials': materials, 'accessors': accs, 'bufferViews': views,
           'buffers': [{'byteLength': len(buf), 'uri': 'data:application/octet-stream;base64,' + base64.b64encode(buf).decode()}]}
    open(path, 'w').write(json.dumps(doc, indent=1))
    return doc

v, t = cube((-0.5,-0.5,-0.5), (0.5,0.5,0.5))
tri = ([(0,0,0),(1,0,0),(0,1,0)], [(0,1,2)])
quad = ([(-2,0,-2),(2,0,-2),(2,0,2),(-2,0,2)], [(0,2,1),(0,3,2)])  # faces +y (up)
materials = [{'name': 'red', 'pbrMetallicRoughness': {'baseColorFactor': [1,0,0,1]}},
             {'name': 'blue', 'pbrMetallicRoughness': {'baseColorFactor': [0,0,1,1]}}]
nodes = [
    {'name': 'Root', 'translation': [10,0,0], 'children': [1,2]},
    {'name': 'chair_parent', 'mesh': 0, 'translation': [0,0.5,0], 'rotation': [0,0.70710678,0,0.70710678], 'children': [3]},
    {'name': 'Floor', 'mesh': 2, 'matrix': [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,-1,1]},
    {'name': 'child', 'mesh': 1, 'translation': [0,1,0], 'scale': [2,2,2]},
]
meshes = [[(v, t[:6], 0), (v, t[6:], 1)], [(tri[0], tri[1], None)], [(quad[0], quad[1], None)]]
gltf(meshes, nodes, [{'nodes': [0]}], materials, 'hierarchy.gltf')

doc = gltf([[(tri[0], [(0,1,7)], None)]], [{'name': 'broken', 'mesh': 0}], [{'nodes': [0]}], [], 'bad_index.gltf')
gltf([[(tri[0], [], None)]], [{'name': 'nothing', 'mesh': 0}], [{'nodes': [0]}], [], 'empty_mesh.gltf')
open('bad_json.gltf', 'w').write('{"asset": {"version": "2.0"}, "nodes": [ {"name": ')
open('truncated.glb', 'wb').write(b'glTF' + struct.pack('<II', 2, 5000) + struct.pack('<II', 400, 0x4E4F534A) + b'{"asset":')

obj = ['# two groups', 'v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0', 'v 0 0 1', 'v 1 0 1',
       'g table_top', 'f 1 2 3 4', 'g chair_leg', 'f 1 2 6', 'f 1 6 5']
open('two_groups.obj', 'w').write('\n'.join(obj) + '\n')
nan = gltf([[([(0,0,0),(1,0,0),(0,1,0)], [(0,1,2)], None)]], [{'name': 'thing', 'mesh': 0}], [{'nodes': [0]}], [], 'nan_vertex.gltf')
# Patch the second vertex's y to NaN (glTF JSON cannot hold NaN in min/max: drop them).
raw = bytearray(base64.b64decode(nan['buffers'][0]['uri'].split(',')[1]))
raw[16:20] = struct.pack('<f', float('nan'))
nan['buffers'][0]['uri'] = 'data:application/octet-stream;base64,' + base64.b64encode(bytes(raw)).decode()
del nan['accessors'][0]['min'], nan['accessors'][0]['max']
open('nan_vertex.gltf', 'w').write(json.dumps(nan, indent=1))
open('nan_vertex.ply', 'w').write('\n'.join([
    'ply', 'format ascii 1.0', 'element vertex 3', 'property float x', 'property float y', 'property float z',
    'element face 1', 'property list uchar int vertex_indices', 'end_header',
    '0 0 0', '1 nan 0', '0 1 0', '3 0 1 2']) + '\n')
open('huge.obj', 'w').write('o huge\nv 0 0 0\nv 5000 0 0\nv 0 5000 0\nf 1 2 3\n')
open('degenerate.obj', 'w').write('o flat\nv 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n')

open('tri_ascii.ply', 'w').write('\n'.join([
    'ply', 'format ascii 1.0', 'comment a scan', 'element vertex 4', 'property float x', 'property float y',
    'property float z', 'property uchar red', 'property uchar green', 'property uchar blue',
    'element face 1', 'property list uchar int vertex_indices', 'end_header',
    '0 0 0 255 0 0', '1 0 0 255 0 0', '1 1 0 255 0 0', '0 1 0 255 0 0', '4 0 1 2 3']) + '\n')
hdr = '\n'.join(['ply', 'format binary_little_endian 1.0', 'element vertex 4', 'property double x',
                 'property double y', 'property double z', 'element face 2',
                 'property list uchar uint vertex_index', 'end_header']) + '\n'
body = b''.join(struct.pack('<3d', *p) for p in [(0,0,2),(2,0,2),(2,2,2),(0,2,2)])
body += struct.pack('<B3I', 3, 0, 1, 2) + struct.pack('<B3I', 3, 0, 2, 3)
open('quad_binary.ply', 'wb').write(hdr.encode() + body)
open('bad_number.ply', 'w').write('\n'.join([
    'ply', 'format ascii 1.0', 'element vertex 3', 'property float x', 'property float y', 'property float z',
    'element face 1', 'property list uchar int vertex_indices', 'end_header',
    '0 0 0', '1 zero 0', '0 1 0', '3 0 1 2']) + '\n')
open('bad_index.ply', 'w').write('\n'.join([
    'ply', 'format ascii 1.0', 'element vertex 3', 'property float x', 'property float y', 'property float z',
    'element face 1', 'property list uchar int vertex_indices', 'end_header',
    '0 0 0', '1 0 0', '0 1 0', '3 0 1 9']) + '\n')
