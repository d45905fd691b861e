// Mvfit.Model.cs - the body model (mvfit/model.h).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class ModelHandle : MvfitHandle
    {
        public ModelHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_model_free(handle); return true; }
    }

    /// <summary>C struct mvfit_model_info (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ModelInfo
    {
        public uint Version;
        public int NumVertices;
        public int NumFaces;
        public int NumJoints;
        public int NumBetas;
        public int NumLandmarks;
        public int NumPoseParams;
        /// <summary>1 if the model has pose-corrective blend shapes (posedirs), else 0.</summary>
        public int HasPoseCorrectives;
        /// <summary>Metres, extent along y of the template mesh.</summary>
        public double RestHeight;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public double[] RestMin;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public double[] RestMax;
    }

    /// <summary>Shape (any count up to the model's), pose (3J axis-angle values
    /// in the model's joint order, joint 0 = global orientation: 72 for SMPL's 24
    /// joints) and translation (metres). A new instance is the mean shape in the
    /// zero pose: of SMPL's 72 values, or of `model`'s 3J with BodyParams(model).</summary>
    public class BodyParams
    {
        public double[] Betas = new double[0];
        public double[] Pose = new double[Model.NumPoseParams];
        public double[] Trans = new double[3];

        public BodyParams() { }

        /// <summary>The zero pose of a model of any skeleton (3J values).</summary>
        public BodyParams(Model model)
        {
            if (model == null) throw new ArgumentNullException("model");
            Pose = new double[model.PoseParamCount];
        }
    }

    /// <summary>An immutable SMPL-family body model; safe to use from many threads
    /// at once. Dispose (or let the finalizer) free it after its last use.</summary>
    public sealed class Model : IDisposable
    {
        /// <summary>SMPL's counts (the default body's); other skeletons have their
        /// own: JointCount and PoseParamCount.</summary>
        public const int NumJoints = 24;
        public const int NumPoseParams = 72;

        internal readonly ModelHandle Handle;

        Model(ModelHandle h) { Handle = h; }

        /// <summary>Loads an SMPL-format .npz or an official SMPL / SMPL-H / SMPL-X .pkl (see model.h for keys and errors).</summary>
        public static Model Load(string path)
        {
            ModelHandle h;
            Native.Check(Native.mvfit_model_load(out h, Native.Utf8z(path)));
            return new Model(h);
        }

        /// <summary>The embedded default body ("makehuman", MakeHuman's CC0 body).</summary>
        public static Model Default()
        {
            ModelHandle h;
            Native.Check(Native.mvfit_model_new_default(out h));
            return new Model(h);
        }

        public void Dispose() { Handle.Dispose(); }

        public int NumVertices { get { return Native.mvfit_model_num_vertices(Handle); } }
        public int NumFaces { get { return Native.mvfit_model_num_faces(Handle); } }
        public int NumBetas { get { return Native.mvfit_model_num_betas(Handle); } }
        /// <summary>Expression directions (SMPL-X: 10 or 100; 0 for models without).</summary>
        public int NumExpression
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_model_num_expression(out n, Handle));
                return (int)n.ToUInt64();
            }
        }
        public int NumLandmarks { get { return Native.mvfit_model_num_landmarks(Handle); } }
        public int JointCount { get { return Native.mvfit_model_num_joints(Handle); } }
        /// <summary>3J: the pose values of this model.</summary>
        public int PoseParamCount { get { return 3 * JointCount; } }

        /// <summary>Throws unless `pose` holds this model's 3J values (what says which
        /// argument); the library reads that many.</summary>
        internal void CheckPose(double[] pose, string what)
        {
            int want = PoseParamCount;
            if (pose != null && pose.Length == want) return;
            throw new ArgumentException(what + " holds " + (pose == null ? "no" : pose.Length.ToString()) +
                " values but this model has " + JointCount + " joints: " + want + " pose values expected" +
                (want != NumPoseParams ? " (new BodyParams(model), FitResult.ModelParams())" : ""));
        }

        public ModelInfo Info
        {
            get
            {
                var i = new ModelInfo { Version = 1, RestMin = new double[3], RestMax = new double[3] };
                Native.Check(Native.mvfit_model_get_info(Handle, ref i));
                return i;
            }
        }

        public string Name
        {
            get
            {
                IntPtr p;
                Native.Check(Native.mvfit_model_name(Handle, out p));
                return Native.Utf8(p);
            }
        }

        /// <summary>Triangles, [face][3] vertex indices flattened.</summary>
        public int[] Faces()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_model_faces(Handle, null, UIntPtr.Zero, out n));
            var f = new int[3 * (long)n.ToUInt64()];
            Native.Check(Native.mvfit_model_faces(Handle, f, new UIntPtr((ulong)f.Length), out n));
            return f;
        }

        /// <summary>SMPL's 24 parents (the library's BufferSize error for other
        /// skeletons): JointParents() for any model.</summary>
        public int[] Parents()
        {
            var p = new int[NumJoints];
            Native.Check(Native.mvfit_model_parents(Handle, p, new UIntPtr(NumJoints)));
            return p;
        }

        /// <summary>Parent of each of the model's J joints, any skeleton (-1 for the root).</summary>
        public int[] JointParents()
        {
            UIntPtr n;
            Native.Check(Native.mvfit_model_joint_parents(null, UIntPtr.Zero, out n, Handle));
            var p = new int[(int)n.ToUInt64()];
            Native.Check(Native.mvfit_model_joint_parents(p, n, out n, Handle));
            return p;
        }

        public string JointName(int joint)
        {
            IntPtr p;
            Native.Check(Native.mvfit_model_joint_name(Handle, joint, out p));
            return Native.Utf8(p);
        }

        public int FindJoint(string name)
        {
            int i;
            Native.Check(Native.mvfit_model_joint_find(Handle, Native.Utf8z(name), out i));
            return i;
        }

        public int FindLandmark(string name)
        {
            int i;
            Native.Check(Native.mvfit_model_landmark_find(Handle, Native.Utf8z(name), out i));
            return i;
        }

        public string LandmarkName(int index)
        {
            IntPtr p;
            Native.Check(Native.mvfit_model_landmark_name(Handle, index, out p));
            return Native.Utf8(p);
        }

        public int LandmarkVertex(int index)
        {
            int v;
            Native.Check(Native.mvfit_model_landmark_vertex(Handle, index, out v));
            return v;
        }

        /// <summary>The triangle landmark `index` lies in: its three mesh vertices and their
        /// barycentric weights (sum 1), the landmark being the weighted sum of the posed
        /// vertices (SMPL-X's face embedding); a vertex landmark gives {v, v, v} and {1, 0, 0}.</summary>
        public void LandmarkTriangle(int index, out int[] vertices, out double[] weights)
        {
            if (index < 0) throw new ArgumentOutOfRangeException("index");
            vertices = new int[3];
            weights = new double[3];
            Native.Check(Native.mvfit_model_landmark_triangle(vertices, weights, Handle, new UIntPtr((uint)index)));
        }

        /// <summary>LBS forward: vertices [N][3] and joints [J][3], flattened (p.Pose:
        /// the model's 3J values). Pass null for an output to skip it.</summary>
        public void Forward(BodyParams p, double[] vertices, double[] joints)
        {
            if (p == null) throw new ArgumentNullException("p");
            CheckPose(p.Pose, "Pose");
            if (p.Trans == null || p.Trans.Length != 3)
                throw new ArgumentException("Trans must hold 3 values");
            double[] betas = p.Betas ?? new double[0];
            Native.Check(Native.mvfit_model_forward(Handle, betas.Length == 0 ? null : betas,
                new UIntPtr((uint)betas.Length), p.Pose, p.Trans,
                vertices, new UIntPtr(vertices == null ? 0u : (uint)vertices.Length),
                joints, new UIntPtr(joints == null ? 0u : (uint)joints.Length)));
        }

        /// <summary>The J posed joints, [J][3] flattened (no pass over the mesh).</summary>
        public double[] Joints(BodyParams p)
        {
            var j = new double[PoseParamCount];
            Forward(p, null, j);
            return j;
        }

        /// <summary>The posed mesh, [N][3] flattened.</summary>
        public double[] Vertices(BodyParams p)
        {
            var v = new double[3 * NumVertices];
            Forward(p, v, null);
            return v;
        }

        public void SaveNpz(string path)
        {
            Native.Check(Native.mvfit_model_save_npz(Handle, Native.Utf8z(path)));
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_model_load(out ModelHandle model, byte[] path);
        [DllImport(Lib)] internal static extern int mvfit_model_new_default(out ModelHandle model);
        [DllImport(Lib)] internal static extern void mvfit_model_free(IntPtr model);
        [DllImport(Lib)] internal static extern int mvfit_model_num_vertices(ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_num_faces(ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_num_joints(ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_num_betas(ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_num_expression(out UIntPtr count, ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_num_landmarks(ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_get_info(ModelHandle model, ref ModelInfo info);
        [DllImport(Lib)] internal static extern int mvfit_model_name(ModelHandle model, out IntPtr name);
        [DllImport(Lib)] internal static extern int mvfit_model_faces(ModelHandle model, int[] faces, UIntPtr capacity, out UIntPtr count);
        [DllImport(Lib)] internal static extern int mvfit_model_parents(ModelHandle model, int[] parents, UIntPtr capacity);
        [DllImport(Lib)] internal static extern int mvfit_model_joint_parents([Out] int[] parents, UIntPtr capacity,
            out UIntPtr count, ModelHandle model);
        [DllImport(Lib)] internal static extern int mvfit_model_joint_name(ModelHandle model, int joint, out IntPtr name);
        [DllImport(Lib)] internal static extern int mvfit_model_joint_find(ModelHandle model, byte[] name, out int index);
        [DllImport(Lib)] internal static extern int mvfit_model_landmark_find(ModelHandle model, byte[] name, out int index);
        [DllImport(Lib)] internal static extern int mvfit_model_landmark_name(ModelHandle model, int index, out IntPtr name);
        [DllImport(Lib)] internal static extern int mvfit_model_landmark_vertex(ModelHandle model, int index, out int vertex);
        [DllImport(Lib)] internal static extern int mvfit_model_landmark_triangle(int[] vertices, double[] weights,
            ModelHandle model, UIntPtr index);
        [DllImport(Lib)] internal static extern int mvfit_model_forward(ModelHandle model, double[] betas, UIntPtr numBetas,
            double[] pose, double[] trans, double[] vertices, UIntPtr verticesCapacity, double[] joints, UIntPtr jointsCapacity);
        [DllImport(Lib)] internal static extern int mvfit_model_save_npz(ModelHandle model, byte[] path);
    }
}
