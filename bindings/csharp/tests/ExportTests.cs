// The multi-person glTF scene (GlbSceneWriter) from C#: written, read back.
using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;

namespace Mvfit.Tests
{
    public static class ExportTests
    {
        static double[] Repeat(double[] row, int n) { return Enumerable.Range(0, n).SelectMany(_ => row).ToArray(); }

        // The count, min and max of the key times of node's channel `path` (animation 0).
        static double[] KeyTimes(object g, int node, string path)
        {
            object anim = Json.Arr(Json.Get(g, "animations"))[0];
            foreach (object ch in Json.Arr(Json.Get(anim, "channels")))
            {
                object t = Json.Get(ch, "target");
                if ((double)Json.Get(t, "node") != node || (string)Json.Get(t, "path") != path) continue;
                object smp = Json.Arr(Json.Get(anim, "samplers"))[(int)(double)Json.Get(ch, "sampler")];
                object a = Json.Arr(Json.Get(g, "accessors"))[(int)(double)Json.Get(smp, "input")];
                return new[] { (double)Json.Get(a, "count"), (double)Json.Arr(Json.Get(a, "min"))[0],
                               (double)Json.Arr(Json.Get(a, "max"))[0] };
            }
            throw new CheckFailed("no " + path + " channel for node " + node);
        }

        public static void GlbSceneHoldsEveryPerson()
        {
            Model m = ModelTests.Shared;
            int P = m.PoseParamCount;
            string dir = Path.GetTempPath(), pid = System.Diagnostics.Process.GetCurrentProcess().Id.ToString();
            string path = Path.Combine(dir, "mvfit-cs-scene-" + pid + ".glb");
            var pose = new double[P];
            pose[3 * 18 + 1] = -0.8;
            using (var w = new GlbSceneWriter(path, m))
            {
                // Person 0 in scene frames 0..3 (two batches), person 3 in 2..5, interleaved.
                w.Add(0, 0, Repeat(pose, 2), new double[] { 0, 0, 0, 0.1, 0, 0 });
                w.Add(3, 2, Repeat(pose, 4), Repeat(new double[] { 1, 0, 0 }, 4));
                w.Add(0, 2, Repeat(pose, 2), Repeat(new double[] { 0.2, 0, 0 }, 2));
                Check.Throws(ErrorCode.Shape, () => w.Add(0, 4, new double[5], new double[3]), "pose length");
                var nan = (double[])pose.Clone();
                nan[4] = double.NaN;
                Check.Throws(ErrorCode.NonFinite, () => w.Add(0, 4, nan, new double[3]), "NaN pose");
                Check.Throws(ErrorCode.InvalidArgument, () => w.Add(0, 3, pose, new double[3]), "frame not after the last");
                Check.Throws(ErrorCode.InvalidArgument, () => w.Add(-1, 0, pose, new double[3]), "negative id");
                Check.Throws(ErrorCode.InvalidArgument, () => w.SetShape(0, new double[m.NumBetas + 1]), "too many betas");
                w.SetShape(0, new[] { 0.5 });
                Check.Throws(ErrorCode.InvalidArgument, () => w.Finish(), "a person without shape");
                Check.True(!File.Exists(path), "no file before a successful Finish");
                w.SetShape(3, new[] { -1.0, 0.3 });
                w.Finish();
                Check.Throws(ErrorCode.InvalidArgument, () => w.Add(0, 9, pose, new double[3]), "finished");
            }
            byte[] b = File.ReadAllBytes(path);
            File.Delete(path);
            int bin;
            object g = Json.ReadGlb(b, out bin);
            Check.Equal("2.0", (string)Json.Get(Json.Get(g, "asset"), "version"), "glTF version");
            Check.Equal((double)bin, (double)Json.Get(Json.Arr(Json.Get(g, "buffers"))[0], "byteLength"), "buffer = BIN chunk");
            List<object> skins = Json.Arr(Json.Get(g, "skins")), nodes = Json.Arr(Json.Get(g, "nodes"));
            Check.Equal(2, skins.Count, "one skin per person");
            Check.Equal(2, Json.Arr(Json.Get(g, "meshes")).Count, "one mesh per person");
            Check.Equal(1, Json.Arr(Json.Get(g, "animations")).Count, "one animation");
            var want = new[] { new[] { 0, 0, 4 }, new[] { 3, 2, 4 } };  // id, first frame, frames
            for (int s = 0; s < 2; ++s)
            {
                string name = "person_" + want[s][0];
                Check.Equal(name, (string)Json.Get(skins[s], "name"), "skin name");
                List<object> joints = Json.Arr(Json.Get(skins[s], "joints"));
                Check.Equal(m.JointCount, joints.Count, name + ": the model's joints");
                object node = nodes.First(n => (string)Json.Get(n, "name") == name);
                Check.True(Json.Get(node, "skin") != null && Json.Get(node, "mesh") != null, name + ": skinned mesh node");
                double[] k = KeyTimes(g, (int)(double)joints[0], "translation");
                Check.Equal((double)want[s][2], k[0], name + ": translation keys");
                Check.Near(want[s][1] / 30.0, k[1], 1e-6, name + ": first key time");
                Check.Near((want[s][1] + want[s][2] - 1) / 30.0, k[2], 1e-6, name + ": last key time");
                Check.Near(0.0, KeyTimes(g, (int)(double)joints[0], "scale")[1], 1e-9, name + ": visibility keyed from 0");
            }
            // Disposed unfinished: nothing at the path; a missing folder is an I/O error.
            string p2 = Path.Combine(dir, "mvfit-cs-unfinished-" + pid + ".glb");
            using (var w = new GlbSceneWriter(p2, m)) w.Add(1, 0, pose, new double[3]);
            Check.True(!File.Exists(p2), "an unfinished writer leaves no file");
            Check.Throws(ErrorCode.Io, () => new GlbSceneWriter(Path.Combine(dir, "no-such-dir-" + pid, "x.glb"), m).Dispose(),
                         "missing folder");
        }
    }
}
