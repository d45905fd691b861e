// Mvfit.Export.cs - writing meshes and animated glTF takes (mvfit/export.h).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    public enum MeshFormat : int { Obj = 0, Ply = 1 }

    /// <summary>C struct mvfit_glb_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeGlbOptions
    {
        public uint version;
        public uint z_up;
        public double fps;
    }

    public static class Export
    {
        /// <summary>Writes a triangle mesh: vertices [N][3], faces [F][3] (0-based) flattened.</summary>
        public static void Mesh(string path, MeshFormat format, double[] vertices, int[] faces)
        {
            if (vertices == null || vertices.Length % 3 != 0) throw new ArgumentException("vertices must hold [N][3] values");
            if (faces == null || faces.Length % 3 != 0) throw new ArgumentException("faces must hold [F][3] values");
            Native.Check(Native.mvfit_mesh_write(Native.Utf8z(path), (int)format, vertices, (uint)(vertices.Length / 3),
                                                 faces, (uint)(faces.Length / 3)));
        }

        /// <summary>Writes a glTF 2.0 binary of a take: the model with betas baked in,
        /// skinned, animated by poses [frames][3J] (the model's pose values: 72 for
        /// SMPL) and trans [frames][3] (flattened).</summary>
        public static void Glb(string path, Model model, double[] betas, double[] poses, double[] trans,
                               bool zUp = false, double fps = 30)
        {
            if (model == null) throw new ArgumentNullException("model");
            int per = model.PoseParamCount;
            if (poses == null || poses.Length == 0 || poses.Length % per != 0)
                throw new ArgumentException("poses must hold [frames][" + per + "] values (this model has " +
                                            model.JointCount + " joints)");
            int frames = poses.Length / per;
            if (trans == null || trans.Length != 3 * frames)
                throw new MvfitException(ErrorCode.Shape, "trans must hold 3 values per frame (" + frames + " frames)");
            var o = new NativeGlbOptions();
            Native.Check(Native.mvfit_glb_options_init(ref o, 1));
            o.z_up = zUp ? 1u : 0u;
            o.fps = fps;
            betas = betas ?? new double[0];
            Native.Check(Native.mvfit_glb_write_model(Native.Utf8z(path), model.Handle, betas.Length == 0 ? null : betas,
                                                      new UIntPtr((uint)betas.Length), poses, trans, (uint)frames, ref o));
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_mesh_write(byte[] path, int format, double[] vertices, uint numVertices,
            int[] faces, uint numFaces);
        [DllImport(Lib)] internal static extern int mvfit_glb_options_init(ref NativeGlbOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_glb_write_model(byte[] path, ModelHandle model, double[] betas,
            UIntPtr numBetas, double[] poses, double[] trans, uint numFrames, ref NativeGlbOptions o);
    }
}
